"""``hypergap aero`` stages: reading a large STL into a checked PanelMesh, and the deck.

Mesh: the closed ellipsoid of bench_panel (81,920 triangles) written as a binary STL (a triangle
soup: its vertices are merged on read).  Deck: 3 Mach x 6 alpha conditions with Cp per face
(what the command writes to cp.vtu).  CPU time of each stage (one BLAS thread) and the peak
traced memory of the deck; no target in issue 18, the figures are for the record.
"""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np

from benchmarks._harness import Measurement, best_cpu_time, peak_traced_mib
from hypergap.aero.deck import compute_deck
from hypergap.aero.importers import default_reference, read_surface
from hypergap.aero.primitives import ellipsoid


def run() -> list[Measurement]:
    mesh = ellipsoid((4.0, 1.0, 0.6), 6)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "ellipsoid.stl"
        mesh.to_file(path)
        t_read = best_cpu_time(lambda: read_surface(path), repeat=3)
        t_repair = best_cpu_time(lambda: read_surface(path, repair=True), repeat=3)
        imported = read_surface(path).mesh
    ref = default_reference(imported)
    mach = np.array([4.0, 6.0, 8.0])
    alpha = np.radians([-2.0, 0.0, 2.0, 4.0, 6.0, 8.0])
    t_deck = best_cpu_time(lambda: compute_deck(imported, ref, mach, alpha), repeat=3)
    mem = peak_traced_mib(lambda: compute_deck(imported, ref, mach, alpha))
    n = imported.n_faces
    return [
        Measurement(f"read_surface STL, {n} faces (merge + checks)", t_read, "s"),
        Measurement(f"read_surface STL --repair, {n} faces", t_repair, "s"),
        Measurement(f"compute_deck {n} faces x 18 conditions, with Cp", t_deck, "s"),
        Measurement(f"compute_deck peak traced memory, {n} faces x 18", mem, "MiB"),
    ]

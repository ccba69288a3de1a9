"""Triangulated surfaces shared by geometry and aerodynamics.

:class:`PanelMesh` (a validated, read-only triangle surface with topology checks and file I/O)
and :class:`Reference` (reference area, length and moment point).  The geometry builds meshes;
the panel aerodynamics integrates loads on them; neither depends on the other, so the mesh sits
below both (docs/architecture.md, "Layers").  Frame: body x aft, y starboard, z up [m]
(docs/architecture.md, "Frames and signs").
"""

from hypergap.mesh.panel_mesh import STL_MERGE_RTOL, PanelMesh
from hypergap.mesh.reference import Reference

__all__ = ["STL_MERGE_RTOL", "PanelMesh", "Reference"]

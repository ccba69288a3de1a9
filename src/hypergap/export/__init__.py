"""Exports of a hypergap model to other tools (JSBSim)."""

from hypergap.export.jsbsim import JsbsimExport, JsbsimTrim, export_jsbsim

__all__ = ["JsbsimExport", "JsbsimTrim", "export_jsbsim"]

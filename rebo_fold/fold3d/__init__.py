"""Folded 3D REBO: rest-state meshes, nested double layers, printable solids."""

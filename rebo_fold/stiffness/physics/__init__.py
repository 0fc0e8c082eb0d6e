"""Physics stiffness model (placeholder docstring replaced below)."""

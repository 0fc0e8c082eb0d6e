"""Spec, derived geometry, crease pattern and rest state of a REBO (pure computation)."""

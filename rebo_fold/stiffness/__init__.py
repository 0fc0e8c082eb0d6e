"""Stiffness prediction and stiffness-targeted design."""

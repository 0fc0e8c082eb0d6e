"""Intervals and the designer: the interval every physics K carries, scaling laws, inverse design."""

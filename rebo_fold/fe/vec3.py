"""3-vectors and 3x3 matrices over many elements, stored component-first: a vector field is (3, *N), a
matrix field (3, 3, *N) with ``A[i, j]`` its entry (i, j).

Why: the corotational forces do a few dozen 3x3 operations on every element state, tens of thousands of
states at a time (``corotational.fd_tangent``).  numpy's batched ``@`` and ``einsum`` over (..., 3, 3)
stacks loop over the small axes per element; written out component by component, each step is one
operation over a long contiguous array, 2-3x faster in all.  The trailing shapes broadcast as numpy's do,
but both operands must have as many trailing axes (pad with None): otherwise a component axis would pair
with a trailing one.
"""

from __future__ import annotations

import numpy as np


def dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def norm(a: np.ndarray) -> np.ndarray:
    return np.sqrt(dot(a, a))


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.stack([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def mv(A: np.ndarray, v: np.ndarray) -> np.ndarray:
    """A v."""
    return A[:, 0] * v[0] + A[:, 1] * v[1] + A[:, 2] * v[2]


def mtv(A: np.ndarray, v: np.ndarray) -> np.ndarray:
    """A^T v."""
    return A[0] * v[0] + A[1] * v[1] + A[2] * v[2]


def mm(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A B."""
    return A[:, 0, None] * B[0] + A[:, 1, None] * B[1] + A[:, 2, None] * B[2]


def mtm(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """A^T B."""
    return A[0, :, None] * B[0] + A[1, :, None] * B[1] + A[2, :, None] * B[2]


def skew_part(A: np.ndarray) -> np.ndarray:
    """(A - A^T) as the vector v with [v]x = A - A^T."""
    return np.stack([A[2, 1] - A[1, 2], A[0, 2] - A[2, 0], A[1, 0] - A[0, 1]])


def log_map(A: np.ndarray) -> np.ndarray:
    """Rotation vectors (3, *N) of rotation matrices (3, 3, *N) with angles below pi."""
    c = np.clip((A[0, 0] + A[1, 1] + A[2, 2] - 1.0) / 2.0, -1.0, 1.0)
    th = np.arccos(c)
    small = th < 1e-6
    factor = np.where(small, 0.5 + th ** 2 / 12.0, th / (2.0 * np.where(small, 1.0, np.sin(th))))
    return factor * skew_part(A)


def ts_inverse_t(theta: np.ndarray, g: np.ndarray) -> np.ndarray:
    """T_s(theta)^-T g, T_s^-1 mapping the spatial spin of exp([theta]x) to the change of theta:
    T_s^-1 = I (1 - c th^2) - [theta]x / 2 + c theta theta^T, c = (1 - (th/2) cot(th/2)) / th^2."""
    th2 = dot(theta, theta)
    th = np.sqrt(th2)
    small = th < 1e-4
    safe = np.where(small, 1.0, th)
    half = safe / 2.0
    c = np.where(small, 1.0 / 12.0 + th2 / 720.0, (1.0 - half / np.tan(half)) / safe ** 2)
    return (1.0 - c * th2) * g + 0.5 * cross(theta, g) + (c * dot(theta, g)) * theta

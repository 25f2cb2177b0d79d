"""Arithmetic whose last bits do not depend on the CPU it runs on.

Contact physics is chaotic: a difference in the last bit of one joint target grows, over
thousands of steps, into a grasp that holds or slips, so an episode is only reproducible
across machines if every number computed on its way is. Two things in numpy are not:

- its float64 transcendental ufuncs (``arccos``, ``arctan2``, ``exp``, ``power``, ...) are
  dispatched at run time to SIMD versions (AVX-512 with SVML, AVX2, the baseline) whose
  results differ in the last bits, scalars included. The episode path calls :mod:`math` on
  Python floats instead: the C library's functions, which PyBullet calls as well;
- ``@``, ``numpy.dot``, ``numpy.linalg.norm``, ``lstsq`` and ``inv`` call OpenBLAS/LAPACK,
  whose kernels are chosen for the CPU (Haswell, SkylakeX, ...) and sum in other orders, with
  or without fused multiply-adds. The products below are elementwise products summed in a
  fixed order, the solves are done on Python floats; elementwise ``*``, ``+``, ``/`` and
  ``sqrt`` are correctly rounded on every CPU.

What is left is the C library's: glibc's libm takes other code paths (other last bits) on a
CPU without AVX2 and FMA, in PyBullet as in :mod:`math`, so episodes are the same on every
x86-64-v3 CPU (Intel since Haswell, AMD since Zen) for the same glibc, numpy and PyBullet.
``tests/sim/test_portable.py`` runs an episode with numpy's AVX-512 versions and OpenBLAS's
kernels for this CPU, and without, and requires the very same trajectory.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

EPSILON = float(np.finfo(float).eps)


def matmul(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """``a @ b`` for small arrays (vector or matrix times vector or matrix), without BLAS.

    >>> matmul([[0.0, -1.0], [1.0, 0.0]], [[1.0, 2.0], [3.0, 4.0]]).tolist()
    [[-3.0, -4.0], [1.0, 2.0]]
    >>> matmul([[1.0, 2.0], [3.0, 4.0]], [1.0, 1.0]).tolist()
    [3.0, 7.0]
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if b.ndim == 1:
        return (a * b).sum(axis=-1)
    return (a[..., :, None] * b).sum(axis=-2)


def dot(a: ArrayLike, b: ArrayLike) -> float:
    """The dot product of two vectors, without BLAS.

    >>> dot([1.0, 2.0, 3.0], [4.0, 5.0, 6.0])
    32.0
    """
    return float(matmul(a, b))


def norm(v: ArrayLike) -> float:
    """The Euclidean length of a vector, without BLAS.

    >>> norm([3.0, 4.0])
    5.0
    """
    return math.sqrt(dot(v, v))


def inverse(m: ArrayLike) -> np.ndarray:
    """The inverse of a small invertible square matrix, by Gauss-Jordan elimination with
    partial pivoting on Python floats, without LAPACK.

    >>> inverse([[2.0, 0.0], [1.0, 1.0]]).tolist()
    [[0.5, 0.0], [-0.5, 1.0]]
    """
    square = np.asarray(m, dtype=float)
    n = len(square)
    rows = [[*map(float, row), *(float(i == j) for j in range(n))] for i, row in enumerate(square)]
    for column in range(n):
        pivot = max(range(column, n), key=lambda r: abs(rows[r][column]))
        assert rows[pivot][column] != 0.0, "a singular matrix"
        rows[column], rows[pivot] = rows[pivot], rows[column]
        head = [value / rows[column][column] for value in rows[column]]
        rows[column] = head
        for r in range(n):
            factor = rows[r][column]
            if r != column and factor != 0.0:
                rows[r] = [a - factor * b for a, b in zip(rows[r], head, strict=True)]
    return np.array([row[n:] for row in rows])


def least_squares(a: ArrayLike, b: ArrayLike) -> np.ndarray:
    """The least-squares solution of smallest norm of ``a @ x = b`` for a matrix ``a`` of two
    rows: ``a.T`` times the pseudo-inverse of the 2 x 2 matrix ``a @ a.T``, whose eigenvectors
    are found in closed form. It is ``numpy.linalg.lstsq(a, b, rcond=None)``'s answer up to
    rounding, but for the cut-off: a direction is dropped when its squared singular value is
    within ``max(a.shape)`` epsilons of the largest one (rounding in ``a @ a.T`` hides smaller
    ones), ``lstsq`` drops it when its singular value is.

    >>> least_squares([[1.0, 0.0, 0.0], [0.0, 2.0, 0.0]], [1.0, 1.0]).round(12).tolist()
    [1.0, 0.5, 0.0]
    >>> least_squares([[1.0, 1.0], [1.0, 1.0]], [2.0, 2.0]).round(12).tolist()
    [1.0, 1.0]
    """
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape[0] == 2 and b.shape == (2,), "a matrix of two rows and a vector of two"
    gram = matmul(a, a.T)
    p, q, r = float(gram[0, 0]), float(gram[0, 1]), float(gram[1, 1])
    mean, radius = (p + r) / 2, math.hypot((p - r) / 2, q)
    large = mean + radius
    if large <= 0.0:
        return np.zeros(a.shape[1])
    small = max(0.0, (p * r - q * q) / large)
    angle = math.atan2(2 * q, p - r) / 2
    directions = np.array([[math.cos(angle), math.sin(angle)], [-math.sin(angle), math.cos(angle)]])
    cutoff = EPSILON * max(a.shape) * large
    inverse = np.zeros((2, 2))
    for value, direction in zip((large, small), directions, strict=True):
        if value > cutoff:
            inverse = inverse + np.outer(direction, direction) / value
    return matmul(a.T, matmul(inverse, b))

"""pymdptoolbox's ``example`` module: forest, rand and small, with its layouts (P (A, S, S),
R (S, A) or (A, S, S)); the generators follow pymdptoolbox's definitions."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .._core import InvalidArgument


def forest(S=3, r1=4, r2=2, p=0.1, is_sparse=False):
    """The forest-management problem (pymdptoolbox ``example.forest``): S age classes; action 0
    waits (the forest ages, or burns with probability p back to age 0; waiting in the oldest
    class earns r1), action 1 cuts (back to age 0, earning 1, or r2 in the oldest class, 0 in
    the youngest). Returns (P, R) with P (2, S, S) and R (S, 2)."""
    if S <= 1:
        raise InvalidArgument("forest: S must be greater than 1")
    if r1 <= 0 or r2 <= 0:
        raise InvalidArgument("forest: r1 and r2 must be positive")
    if not 0 <= p <= 1:
        raise InvalidArgument("forest: p must be in [0, 1]")
    P = np.zeros((2, S, S))
    P[0, :, :] = (1 - p) * np.diag(np.ones(S - 1), 1)
    P[0, :, 0] = p
    P[0, S - 1, S - 1] = 1 - p
    P[1, :, 0] = 1
    R = np.zeros((S, 2))
    R[S - 1, 0] = r1
    R[:, 1] = np.ones(S)
    R[0, 1] = 0
    R[S - 1, 1] = r2
    if is_sparse:
        return [sp.csr_matrix(P[a]) for a in range(2)], R
    return P, R


def rand(S, A, is_sparse=False, mask=None):
    """A random MDP (pymdptoolbox ``example.rand``): for each action and state a random set of
    successors (``mask``, or each state with a random density), random probabilities over them
    and rewards uniform in [-1, 1). Draws from numpy's global generator, so
    ``np.random.seed`` makes it reproducible. Returns P (A, S, S) and R (A, S, S) (lists of
    sparse matrices when ``is_sparse``)."""
    if S < 1 or A < 1:
        raise InvalidArgument("rand: S and A must be at least 1")
    if mask is not None:
        mask = np.asarray(mask)
        if mask.shape not in ((A, S, S), (S, S)):
            raise InvalidArgument(f"rand: mask must be (A, S, S) or (S, S), got {mask.shape}")
    P = np.zeros((A, S, S))
    R = np.zeros((A, S, S))
    for a in range(A):
        for s in range(S):
            if mask is None:
                m = np.random.random(S)
                r = np.random.random()
                m = (m > r).astype(float)
            elif mask.ndim == 3:
                m = mask[a, s].astype(float)
            else:
                m = mask[s].astype(float)
            if m.sum() == 0:
                m[np.random.randint(0, S)] = 1.0
            row = m * np.random.random(S)
            if row.sum() == 0:  # the random weights may vanish on a one-state mask
                row = m
            P[a, s] = row / row.sum()
            R[a, s] = m * (2 * np.random.random(S) - 1)
    if is_sparse:
        return ([sp.csr_matrix(P[a]) for a in range(A)],
                [sp.csr_matrix(R[a]) for a in range(A)])
    return P, R


def small():
    """pymdptoolbox's two-state, two-action example: P (2, 2, 2) and R (2, 2)."""
    P = np.array([[[0.5, 0.5], [0.8, 0.2]], [[0.0, 1.0], [0.1, 0.9]]])
    R = np.array([[5.0, 10.0], [-1.0, 2.0]])
    return P, R

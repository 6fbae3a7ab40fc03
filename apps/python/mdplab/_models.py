"""Models from numpy/scipy data (pymdptoolbox's layouts and the state–action row form), and
the numpy/scipy views of a model. Attached to :class:`mdplab.Mdp` by ``mdplab/__init__.py``."""

from __future__ import annotations

import numbers

import numpy as np
import scipy.sparse as sp

from . import _core
from ._core import ModelError


def _real_array(name, x):
    """``x`` as a float64 array, or ModelError naming ``name`` when it is not real numbers."""
    if sp.issparse(x):
        raise ModelError(f"{name}: expected a dense array here, got a sparse matrix")
    try:
        a = np.asarray(x)
    except Exception as e:  # ragged nested lists
        raise ModelError(f"{name}: cannot be read as an array ({e})") from None
    if a.dtype == object:
        try:
            a = a.astype(np.float64)
        except (TypeError, ValueError):
            raise ModelError(
                f"{name}: expected real numbers, got an array of Python objects "
                f"(ragged lists, or values that are not numbers)") from None
    if a.dtype.kind not in "biuf":
        raise ModelError(f"{name}: expected real numbers, got dtype {a.dtype}")
    return a.astype(np.float64, copy=False)


def _sparse_real(name, m):
    if m.dtype.kind not in "biuf":
        raise ModelError(f"{name}: expected real numbers, got dtype {m.dtype}")
    return sp.csr_matrix(m, dtype=np.float64)


def _blocks(name, x):
    """The A blocks of an (A, S, S) quantity: a 3-D array, or a list/tuple/object array of A
    2-D arrays or sparse matrices (pymdptoolbox's sparse layout)."""
    if sp.issparse(x):
        raise ModelError(
            f"{name}: a single sparse matrix is ambiguous; give a list of A sparse matrices "
            f"(one (S, S) matrix per action)")
    if isinstance(x, (list, tuple)) or (isinstance(x, np.ndarray) and x.dtype == object
                                        and x.ndim == 1):
        items = list(x)
        if items and not any(sp.issparse(b) for b in items):
            a = _real_array(name, items)
            if a.ndim == 3:
                return [a[i] for i in range(a.shape[0])]
        return items
    a = _real_array(name, x)
    if a.ndim != 3:
        raise ModelError(f"{name}: expected shape (A, S, S), got {a.shape}")
    return [a[i] for i in range(a.shape[0])]


def _transition_csr(P):
    """The (S·A, S) CSR matrix of pymdptoolbox's P, its rows in (state, action) order."""
    blocks = _blocks("P", P)
    if not blocks:
        raise ModelError("P: there must be at least one action")
    mats = []
    S = None
    for i, b in enumerate(blocks):
        if sp.issparse(b):
            m = _sparse_real(f"P[{i}]", b)
        else:
            a = _real_array(f"P[{i}]", b)
            if a.ndim != 2:
                raise ModelError(f"P[{i}]: expected an (S, S) matrix, got shape {a.shape}")
            m = sp.csr_matrix(a)
        if m.shape[0] != m.shape[1]:
            raise ModelError(f"P[{i}]: expected a square (S, S) matrix, got shape {m.shape}")
        if S is None:
            S = m.shape[0]
        elif m.shape[0] != S:
            raise ModelError(f"P[{i}]: has {m.shape[0]} states, P[0] has {S}")
        mats.append(m)
    if S == 0:
        raise ModelError("P: there must be at least one state")
    A = len(mats)
    big = sp.vstack(mats, format="csr")
    order = (np.arange(A)[None, :] * S + np.arange(S)[:, None]).ravel()
    rows = big[order]
    rows.sum_duplicates()
    rows.sort_indices()
    rows.eliminate_zeros()
    return rows, S, A


def _nonzero_rewards(R, P_rows, S, A):
    """R(s, a, s') for every nonzero of ``P_rows``, from pymdptoolbox's R layouts."""
    counts = np.diff(P_rows.indptr)
    row = np.repeat(np.arange(S * A), counts)
    s_nz, a_nz, t_nz = row // A, row % A, P_rows.indices
    if sp.issparse(R):
        if R.shape == (S, A):
            return _real_array("R", R.toarray())[s_nz, a_nz]
        raise ModelError(f"R: a sparse R must be (S, A) = ({S}, {A}), got {R.shape}; "
                         f"for (A, S, S) give a list of A sparse matrices")
    if isinstance(R, (list, tuple)) and any(sp.issparse(b) for b in R):
        blocks = R
    else:
        a = _real_array("R", R)
        if a.shape == (S,):
            return a[s_nz]
        if a.shape == (S, A):
            return a[s_nz, a_nz]
        if a.shape == (A, S, S):
            return a[a_nz, s_nz, t_nz]
        raise ModelError(
            f"R: expected shape (S,) = ({S},), (S, A) = ({S}, {A}) or (A, S, S) = "
            f"({A}, {S}, {S}), got {a.shape}")
    if len(blocks) != A:
        raise ModelError(f"R: expected {A} matrices (one per action), got {len(blocks)}")
    mats = []
    for i, b in enumerate(blocks):
        m = _sparse_real(f"R[{i}]", b) if sp.issparse(b) else sp.csr_matrix(
            _real_array(f"R[{i}]", b))
        if m.shape != (S, S):
            raise ModelError(f"R[{i}]: expected shape ({S}, {S}), got {m.shape}")
        mats.append(m)
    big = sp.vstack(mats, format="csr")
    return np.asarray(big[a_nz * S + s_nz, t_nz]).ravel().astype(np.float64)


def _names(given, n, prefix, what):
    if given is None:
        return [f"{prefix}{i}" for i in range(n)]
    names = [str(x) for x in given]
    if len(names) != n:
        raise ModelError(f"{what}: expected {n} names, got {len(names)}")
    return names


def _discount(discount):
    if isinstance(discount, bool) or not isinstance(discount, numbers.Real):
        raise ModelError(f"discount: expected a real number in (0, 1], got {discount!r}")
    return float(discount)


def _start(start, S):
    if start is None:
        return None
    a = _real_array("start", start)
    if a.shape != (S,):
        raise ModelError(f"start: expected one probability per state ({S}), got shape {a.shape}")
    return a


def from_arrays(P, R, discount, *, state_names=None, action_names=None, start=None, name="",
                row_sum_tolerance=1e-9):
    """A model from pymdptoolbox's layouts.

    P: an (A, S, S) array, or a list of A (S, S) arrays or scipy.sparse matrices; P[a][s, s']
    is the probability of s' after action a in s. R: (S,) (a reward per state), (S, A)
    (per state and action), or (A, S, S) (per transition; a list of A sparse matrices also
    works). Every state has every action. Raises ModelError naming what is wrong (a bad shape
    or dtype here; a negative, NaN or non-normalised row, by state and action, from the library).
    """
    rows, S, A = _transition_csr(P)
    reward = _nonzero_rewards(R, rows, S, A)
    return _core.Mdp._from_data(
        np.arange(0, S * A + 1, A, dtype=np.int64), np.tile(np.arange(A, dtype=np.int32), S),
        rows.indptr.astype(np.int64), rows.indices.astype(np.int32), rows.data, reward,
        _discount(discount), _names(state_names, S, "s", "state_names"),
        _names(action_names, A, "a", "action_names"), _start(start, S), name or "from_arrays",
        False, float(row_sum_tolerance))


def _int_array(name, x):
    a = np.asarray(x)
    if a.dtype.kind not in "iu" or a.ndim != 1:
        raise ModelError(f"{name}: expected a 1-D integer array, got dtype {a.dtype}, shape "
                         f"{a.shape}")
    return a.astype(np.int64)


def from_csr(state_rows, row_actions, P, R, discount, *, state_names=None, action_names=None,
             start=None, name="", cost=False, row_sum_tolerance=1e-9):
    """A model in the library's own state–action row form, with per-state action sets.

    state_rows: S+1 non-decreasing offsets from 0 to the number of rows (state s owns rows
    state_rows[s]..state_rows[s+1]; a state with no rows is terminal). row_actions: the action
    index of each row (each at most once per state). P: a (rows, S) scipy.sparse matrix (or
    dense array) of transition probabilities. R: the reward of each transition, as a sparse
    matrix or dense array of P's shape, or one reward per row (expected reward r(s, a)).
    cost=True reads R as costs (minimised; values are reported negated).
    """
    state_rows = _int_array("state_rows", state_rows)
    row_actions = _int_array("row_actions", row_actions)
    if len(state_rows) < 2 or state_rows[0] != 0 or np.any(np.diff(state_rows) < 0):
        raise ModelError("state_rows: expected S+1 non-decreasing offsets starting at 0")
    S, n_rows = len(state_rows) - 1, int(state_rows[-1])
    if len(row_actions) != n_rows:
        raise ModelError(f"row_actions: state_rows ends at {n_rows} rows but row_actions has "
                         f"{len(row_actions)} entries")
    if n_rows and row_actions.min() < 0:
        raise ModelError("row_actions: action indices must be non-negative")
    A = int(row_actions.max()) + 1 if n_rows else 0
    if action_names is not None:
        A = max(A, len(action_names))
    if sp.issparse(P):
        Pm = _sparse_real("P", P)
    else:
        a = _real_array("P", P)
        if a.ndim != 2:
            raise ModelError(f"P: expected a (rows, S) matrix, got shape {a.shape}")
        Pm = sp.csr_matrix(a)
    if Pm.shape != (n_rows, S):
        raise ModelError(f"P: expected shape (rows, S) = ({n_rows}, {S}), got {Pm.shape}")
    Pm.sum_duplicates()
    Pm.sort_indices()
    Pm.eliminate_zeros()
    counts = np.diff(Pm.indptr)
    if sp.issparse(R) or np.ndim(R) == 2:
        Rm = _sparse_real("R", R) if sp.issparse(R) else sp.csr_matrix(_real_array("R", R))
        if Rm.shape != Pm.shape:
            raise ModelError(f"R: expected P's shape {Pm.shape}, got {Rm.shape}")
        row = np.repeat(np.arange(n_rows), counts)
        reward = np.asarray(Rm[row, Pm.indices]).ravel().astype(np.float64)
    else:
        r = _real_array("R", R)
        if r.shape != (n_rows,):
            raise ModelError(f"R: expected one reward per row ({n_rows},) or P's shape, got "
                             f"{r.shape}")
        reward = np.repeat(r, counts)
    return _core.Mdp._from_data(
        state_rows, row_actions.astype(np.int32), Pm.indptr.astype(np.int64),
        Pm.indices.astype(np.int32), Pm.data, reward, _discount(discount),
        _names(state_names, S, "s", "state_names"), _names(action_names, A, "a", "action_names"),
        _start(start, S), name or "from_csr", bool(cost), float(row_sum_tolerance))


def transitions(self):
    """P as a (rows, S) scipy.sparse CSR matrix, row k being the state–action pair k (its data
    array is the model's own probabilities, read-only)."""
    return sp.csr_matrix((self.probabilities, self.next_states, self.row_nonzeros),
                         shape=(self.num_rows, self.num_states))


def row_table(self):
    """An (S, A) int64 array: the row of action a in state s, or -1 where s lacks a."""
    table = np.full((self.num_states, self.num_actions), -1, dtype=np.int64)
    srow = np.repeat(np.arange(self.num_states), np.diff(self.state_rows))
    table[srow, self.row_actions] = np.arange(self.num_rows)
    return table


def rewards(self):
    """The expected rewards r(s, a) as an (S, A) array (NaN where s lacks action a)."""
    out = np.full((self.num_states, self.num_actions), np.nan)
    srow = np.repeat(np.arange(self.num_states), np.diff(self.state_rows))
    out[srow, self.row_actions] = self.expected_rewards
    return out


def transition_matrices(self):
    """P in pymdptoolbox's sparse layout: a list of A (S, S) CSR matrices (a row of zeros where
    a state lacks the action)."""
    T = transitions(self)
    table = row_table(self)
    S = self.num_states
    out = []
    for a in range(self.num_actions):
        states = np.flatnonzero(table[:, a] >= 0)
        # A selection matrix puts row table[s, a] of T at row s.
        sel = sp.csr_matrix((np.ones(len(states)), (states, table[states, a])),
                            shape=(S, self.num_rows))
        out.append((sel @ T).tocsr())
    return out


def q_matrix(self, q):
    """Per-row values ``q`` (a Solution's q) as an (S, A) array, NaN where s lacks a."""
    q = np.asarray(q, dtype=np.float64)
    if q.shape != (self.num_rows,):
        raise ModelError(f"q: expected one value per row ({self.num_rows},), got {q.shape}")
    out = np.full((self.num_states, self.num_actions), np.nan)
    srow = np.repeat(np.arange(self.num_states), np.diff(self.state_rows))
    out[srow, self.row_actions] = q
    return out

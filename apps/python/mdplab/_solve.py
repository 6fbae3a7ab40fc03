"""The exact solvers, policy evaluation and finite horizons, over the compiled core."""

from __future__ import annotations

import numbers
from dataclasses import dataclass

import numpy as np

from . import _core
from ._core import InvalidArgument, Mdp, Solution


def solve(mdp: Mdp, method: str = "pi", epsilon: float = 1e-6, *, max_iterations: int = 1_000_000,
          mpi_sweeps: int = 10, evaluation: str = "automatic", q: bool = False,
          trace: bool = True) -> Solution:
    """Solves ``mdp`` exactly with ``method`` ('vi', 'gs', 'pi', 'mpi' or 'lp'; see
    docs/solvers.md): the returned values are within ``epsilon`` of V* in every state (certified:
    ``lower <= V* <= upper``, ``error_bound``) and the policy is epsilon-optimal. Discount-1 models
    are solved as stochastic shortest paths. ``q=True`` also fills ``Solution.q`` (per row).

    The GIL is released while the solver runs; Ctrl-C raises KeyboardInterrupt. Raises
    SolverError when no certified answer can be given (its ``remedies`` name the keyword
    arguments that may help, e.g. ``max_iterations``)."""
    if not isinstance(mdp, Mdp):
        raise InvalidArgument(f"solve: expected an mdplab.Mdp, got {type(mdp).__name__}")
    if not isinstance(epsilon, numbers.Real) or not epsilon > 0:
        raise InvalidArgument(f"epsilon must be a positive number, got {epsilon!r}")
    return _core._solve(mdp, str(method), float(epsilon), int(max_iterations), int(mpi_sweeps),
                        str(evaluation), bool(q), bool(trace))


@dataclass(frozen=True)
class Evaluation:
    """The exact value of a policy (mdplab.evaluate)."""

    value: np.ndarray
    """v_pi per state (0 in terminal states)."""
    error_bound: float
    """Guaranteed bound on max_s |value(s) - v_pi(s)| (residual times the inverse's norm)."""
    method: str
    """The linear solver used: 'direct' (UMFPACK) or 'iterative' (BiCGSTAB)."""
    iterations: int
    """BiCGSTAB iterations or refinement steps."""
    seconds: float
    """Wall time."""


def _policy_rows(mdp: Mdp, policy) -> np.ndarray:
    from ._models import row_table
    a = np.asarray(policy)
    if a.dtype.kind not in "iu" or a.shape != (mdp.num_states,):
        raise InvalidArgument(
            f"a deterministic policy is one action index per state ({mdp.num_states},) of "
            f"integers; got dtype {a.dtype}, shape {a.shape}")
    table = row_table(mdp)
    rows = np.full(mdp.num_states, -1, dtype=np.int64)
    terminal = np.asarray(mdp.terminal)
    for s in np.flatnonzero(~terminal):
        act = int(a[s])
        if not 0 <= act < mdp.num_actions or table[s, act] < 0:
            raise InvalidArgument(
                f"policy: action {act} is not available in state '{mdp.state_names[s]}'")
        rows[s] = table[s, act]
    return rows


def evaluate(mdp: Mdp, policy, *, method: str = "automatic") -> Evaluation:
    """The exact value of ``policy``: solves (I - gamma P_pi) v = r_pi (UMFPACK, or BiCGSTAB for
    large systems), with a certified error bound.

    ``policy`` is an action index per state (integers; terminal states are ignored), or an
    (S, A) array of probabilities pi(a|s) (a stochastic policy; zero on missing actions).
    With discount 1 the policy must terminate from every state (else SolverError)."""
    a = np.asarray(policy)
    if a.ndim == 2:
        if a.dtype.kind not in "biuf" or a.shape != (mdp.num_states, mdp.num_actions):
            raise InvalidArgument(
                f"a stochastic policy is an (S, A) = ({mdp.num_states}, {mdp.num_actions}) "
                f"array of probabilities; got dtype {a.dtype}, shape {a.shape}")
        a = a.astype(np.float64)
        srow = np.repeat(np.arange(mdp.num_states), np.diff(mdp.state_rows))
        pi = a[srow, np.asarray(mdp.row_actions)]
        d = _core._evaluate_stochastic(mdp, pi, method)
    else:
        d = _core._evaluate_rows(mdp, _policy_rows(mdp, a), method)
    return Evaluation(**{k: d[k] for k in ("value", "error_bound", "method", "iterations",
                                           "seconds")})


@dataclass(frozen=True)
class FiniteHorizonSolution:
    """Backward induction over a horizon H (mdplab.finite_horizon)."""

    value: np.ndarray
    """(H+1, S): value[t, s] is the optimal value from s with H - t decisions left;
    value[H] is the terminal value."""
    policy: np.ndarray
    """(H, S): the optimal action index at stage t (-1 in terminal states)."""
    error_bound: float
    """Bound on the rounding of the backups (backward induction itself is exact)."""
    seconds: float
    """Wall time."""


def finite_horizon(mdp: Mdp, horizon: int, terminal_values=None) -> FiniteHorizonSolution:
    """The optimal non-stationary policy of an H-step problem by backward induction (Puterman
    §4.5): V_H = terminal_values (0 if None), V_t = T V_{t+1} with the model's discount."""
    if isinstance(horizon, bool) or not isinstance(horizon, numbers.Integral):
        raise InvalidArgument(f"horizon must be an integer, got {horizon!r}")
    tv = None
    if terminal_values is not None:
        tv = np.asarray(terminal_values, dtype=np.float64)
    d = _core._finite_horizon(mdp, int(horizon), tv)
    return FiniteHorizonSolution(d["value"], d["policy"], d["error_bound"], d["seconds"])


def q_values(mdp: Mdp, values) -> np.ndarray:
    """Q(s, a) = r(s, a) + gamma sum_s' P(s'|s, a) v(s') for every row (S&B eq. 3.20)."""
    return _core._q_values(mdp, np.asarray(values, dtype=np.float64))

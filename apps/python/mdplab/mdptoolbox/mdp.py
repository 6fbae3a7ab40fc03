"""pymdptoolbox's ``mdp`` module over mdplab's certified solvers.

Same classes, constructor signatures and attributes (``run()``, ``V``, ``policy``, ``iter``,
``time``), so a pymdptoolbox script runs after changing its import. The difference is what
the numbers are: pymdptoolbox's value iteration stops once its policy is epsilon-optimal and
returns values short of V*; here every solver returns V* itself, certified to within
``error_bound`` (about 1e-9 of the value scale; ``lower <= V* <= upper`` per state), whatever
``epsilon`` and ``max_iter`` say. ``iter`` is then the number of iterations mdplab needed for
that certificate. docs/python.md ("Migrating from pymdptoolbox") lists every difference.
"""

from __future__ import annotations

import time as _time

import numpy as np

from .._core import InvalidArgument, Mdp, SolverError
from .._solve import finite_horizon as _finite_horizon
from .._solve import solve as _solve
from ..envs import Learner as _Learner
from ..envs import MdpEnv as _MdpEnv

__all__ = ["MDP", "FiniteHorizon", "LP", "PolicyIteration", "PolicyIterationModified",
           "QLearning", "RelativeValueIteration", "ValueIteration", "ValueIterationGS"]

# Certified error bound asked of every solver, relative to the value scale max|r|/(1 - γ).
_RELATIVE_EPSILON = 1e-9


class MDP:
    """pymdptoolbox's base class: checks and stores the model. ``transitions`` is P as (A, S, S)
    or a list of A (S, S) (sparse) matrices; ``reward`` is R as (S,), (S, A) or (A, S, S)."""

    def __init__(self, transitions, reward, discount, epsilon, max_iter, skip_check=False):
        if discount is not None:
            discount = float(discount)
            if not 0.0 < discount <= 1.0:
                raise InvalidArgument(f"discount must be in (0, 1], got {discount}")
        self.discount = discount
        self.epsilon = epsilon
        self.max_iter = max_iter
        self.skip_check = skip_check
        self.model = Mdp.from_arrays(transitions, reward, 1.0 if discount is None else discount,
                                     name=type(self).__name__)
        self.S = self.model.num_states
        self.A = self.model.num_actions
        self.P = tuple(self.model.transition_matrices())
        rewards = self.model.rewards
        self.R = tuple(np.ascontiguousarray(rewards[:, a]) for a in range(self.A))
        self.V = None
        self.policy = None
        self.time = None
        self.iter = 0
        self.verbose = False
        self.error_bound = None
        self.lower = None
        self.upper = None
        self.solution = None

    def _epsilon(self) -> float:
        r = np.abs(np.asarray(self.model.expected_rewards))
        scale = (r.max() if len(r) else 0.0) / (1.0 - self.discount if self.discount < 1 else 1.0)
        return _RELATIVE_EPSILON * max(1.0, scale)

    def _run_solver(self, method: str, **options) -> None:
        start = _time.perf_counter()
        sol = _solve(self.model, method, self._epsilon(), **options)
        self.time = _time.perf_counter() - start
        self.solution = sol
        self.V = tuple(float(x) for x in sol.value)
        self.policy = tuple(int(x) for x in sol.policy)
        self.iter = int(sol.iterations)
        self.error_bound = float(sol.error_bound)
        self.lower = np.array(sol.lower)
        self.upper = np.array(sol.upper)

    def run(self):
        """Solves the model (each subclass with its method)."""
        raise NotImplementedError("use one of the solver classes (ValueIteration, ...)")

    def setSilent(self):  # noqa: N802 - pymdptoolbox's name
        """Turns verbose output off (mdplab prints nothing anyway)."""
        self.verbose = False

    def setVerbose(self):  # noqa: N802 - pymdptoolbox's name
        """Accepted for compatibility; mdplab's solvers report through Solution.trace."""
        self.verbose = True


class ValueIteration(MDP):
    """Value iteration (Jacobi sweeps, span stopping with MacQueen bounds): returns V* within
    ``error_bound``, not pymdptoolbox's early-stopped values."""

    def __init__(self, transitions, reward, discount, epsilon=0.01, max_iter=1000,
                 initial_value=0, skip_check=False):
        super().__init__(transitions, reward, discount, epsilon, max_iter, skip_check)
        self.initial_value = initial_value

    def run(self):
        """Runs value iteration to a certified V*."""
        self._run_solver("vi")


class ValueIterationGS(ValueIteration):
    """Gauss–Seidel value iteration, certified by a Jacobi backup."""

    def __init__(self, transitions, reward, discount, epsilon=0.01, max_iter=10,
                 initial_value=0, skip_check=False):
        super().__init__(transitions, reward, discount, epsilon, max_iter, initial_value,
                         skip_check)

    def run(self):
        """Runs Gauss–Seidel value iteration to a certified V*."""
        self._run_solver("gs")


class PolicyIteration(MDP):
    """Howard's policy iteration with exact (sparse LU) evaluation; P is never densified.
    ``policy0`` and ``eval_type`` are accepted for compatibility: mdplab always evaluates
    exactly, from its own initial policy."""

    def __init__(self, transitions, reward, discount, policy0=None, max_iter=1000, eval_type=0,
                 skip_check=False):
        super().__init__(transitions, reward, discount, None, max_iter, skip_check)
        if policy0 is not None and np.shape(policy0) != (self.S,):
            raise InvalidArgument(f"policy0 must have one action per state ({self.S},)")
        self.policy0 = policy0
        self.eval_type = eval_type

    def run(self):
        """Runs policy iteration; V is the exact value of the optimal policy found."""
        self._run_solver("pi")


class PolicyIterationModified(PolicyIteration):
    """Modified policy iteration (m = 10 partial-evaluation sweeps per improvement), run to a
    certified V* rather than pymdptoolbox's epsilon stop."""

    def __init__(self, transitions, reward, discount, epsilon=0.01, max_iter=10,
                 skip_check=False):
        MDP.__init__(self, transitions, reward, discount, epsilon, max_iter, skip_check)

    def run(self):
        """Runs modified policy iteration to a certified V*."""
        self._run_solver("mpi")


class LP(MDP):
    """Linear programming (Clp; pymdptoolbox uses cvxopt), certified by exact evaluation."""

    def __init__(self, transitions, reward, discount, skip_check=False):
        super().__init__(transitions, reward, discount, None, None, skip_check)

    def run(self):
        """Solves the primal LP, then certifies the policy by exact evaluation."""
        self._run_solver("lp")


class FiniteHorizon(MDP):
    """Backward induction over N stages. ``V`` is (S, N+1): V[:, n] is the optimal value with
    N - n decisions left (V[:, N] = h); ``policy`` is (S, N)."""

    def __init__(self, transitions, reward, discount, N, h=None, skip_check=False):
        super().__init__(transitions, reward, discount, None, None, skip_check)
        if int(N) < 1:
            raise InvalidArgument("N must be at least 1")
        self.N = int(N)
        self.h = None if h is None else np.asarray(h, dtype=np.float64)

    def run(self):
        """Backward induction: exact up to the rounding of the backups (``error_bound``)."""
        start = _time.perf_counter()
        f = _finite_horizon(self.model, self.N, self.h)
        self.time = _time.perf_counter() - start
        self.V = np.array(f.value).T
        self.policy = np.array(f.policy).T
        self.iter = self.N
        self.error_bound = f.error_bound


class RelativeValueIteration(MDP):
    """Relative value iteration for the average reward (undiscounted, continuing). Iterates
    h ← T h − (T h)(0) until the span of T h − h is within the certified tolerance; the optimal
    gain g* then lies in [min(T h − h), max(T h − h)] (Odoni's bounds, for models whose optimal
    gain is the same from every state), reported as ``gain_lower``/``gain_upper``, with
    ``average_reward`` their midpoint. Runs in numpy over the sparse model."""

    def __init__(self, transitions, reward, epsilon=0.01, max_iter=1000, skip_check=False):
        super().__init__(transitions, reward, None, epsilon, max_iter, skip_check)
        self.average_reward = None
        self.gain_lower = None
        self.gain_upper = None

    def run(self):
        """Iterates to a gain certified within 1e-9 of the reward scale (at most 10⁶ sweeps)."""
        start = _time.perf_counter()
        T = self.model.transitions
        r = np.asarray(self.model.expected_rewards)
        S, A = self.S, self.A
        tol = _RELATIVE_EPSILON * max(1.0, float(np.abs(r).max()))
        h = np.zeros(S)
        # An aperiodicity transform (Puterman §8.5.4) with τ = 1/2 guarantees convergence for
        # periodic chains; it halves the gain of T h − h, which is undone below.
        tau = 0.5
        for it in range(1, 1_000_001):
            q = (r + T @ h).reshape(S, A)
            th = tau * q.max(axis=1) + (1 - tau) * h
            d = (th - h) / tau
            lo, hi = float(d.min()), float(d.max())
            h = th - th[0]
            if hi - lo <= tol:
                break
        else:
            raise SolverError("relative value iteration did not reach a certified gain in 10^6 "
                              "sweeps (is the optimal gain the same from every state?)")
        q = (r + T @ h).reshape(S, A)
        self.time = _time.perf_counter() - start
        self.V = tuple(float(x) for x in h)
        self.policy = tuple(int(x) for x in q.argmax(axis=1))
        self.iter = it
        self.gain_lower, self.gain_upper = lo, hi
        self.average_reward = 0.5 * (lo + hi)
        self.error_bound = 0.5 * (hi - lo)


class QLearning(MDP):
    """Q-learning (S&B §6.5) with mdplab's learner: episodes restart from a uniformly drawn
    state every 100 steps, as in pymdptoolbox; n_iter steps in all; ε-greedy exploration with
    ε = 0.1 and step size α = 0.1 unless given (pymdptoolbox decays both). The seed is drawn
    from numpy's global generator, so ``np.random.seed`` makes a run reproducible. ``Q`` is
    (S, A); ``mean_discrepancy`` the mean |ΔQ| of each 100-step episode. These are estimates:
    ``mdplab.solve`` gives the exact Q*."""

    def __init__(self, transitions, reward, discount, n_iter=10000, skip_check=False,
                 alpha=0.1, epsilon=0.1):
        super().__init__(transitions, reward, discount, None, None, skip_check)
        if int(n_iter) < 10000:
            raise InvalidArgument("n_iter must be at least 10000 (pymdptoolbox's minimum)")
        self.max_iter = int(n_iter)
        self.alpha = alpha
        self.exploration_epsilon = epsilon
        self.Q = None
        self.mean_discrepancy = None

    def run(self):
        """Trains for n_iter steps."""
        start = _time.perf_counter()
        seed = int(np.random.randint(0, 2**31 - 1))
        env = _MdpEnv(self.model, max_episode_steps=100)
        learner = _Learner(env, "q-learning", seed=seed, alpha=self.alpha,
                           epsilon=self.exploration_epsilon)
        discrepancy = []
        q_old = learner.action_values()
        while learner.steps < self.max_iter:
            learner.run_episode(max_steps=min(100, self.max_iter - learner.steps))
            q_new = learner.action_values()
            discrepancy.append(float(np.mean(np.abs(q_new - q_old))))
            q_old = q_new
        self.time = _time.perf_counter() - start
        self.Q = self.model.q_matrix(q_old)
        self.V = tuple(float(x) for x in self.Q.max(axis=1))
        self.policy = tuple(int(x) for x in self.Q.argmax(axis=1))
        self.mean_discrepancy = np.array(discrepancy)
        self.iter = learner.steps

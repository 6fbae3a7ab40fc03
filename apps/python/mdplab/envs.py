"""Gymnasium-style environments over mdplab's models, and learners driven a step at a time.

The environments follow Gymnasium's API (``reset(seed=...) -> (obs, info)``, ``step(a) ->
(obs, reward, terminated, truncated, info)``, ``action_space.n``, ``observation_space.n``)
without depending on Gymnasium: the spaces are small classes with the same attributes.
"""

from __future__ import annotations

import operator
import os
from typing import Any, Optional

import numpy as np

from . import _core
from ._core import InvalidArgument, Mdp, Rng


def _fresh_seed() -> int:
    return int.from_bytes(os.urandom(8), "little")


class Discrete:
    """A finite space {start, ..., start + n - 1} (Gymnasium's ``spaces.Discrete``)."""

    def __init__(self, n: int, start: int = 0, seed: Optional[int] = None):
        self.n = int(n)
        self.start = int(start)
        self.shape = ()
        self.dtype = np.dtype(np.int64)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None) -> None:
        """Reseeds ``sample``."""
        self._rng = np.random.default_rng(seed)

    def sample(self, mask: Optional[np.ndarray] = None) -> int:
        """A uniform element (among those where ``mask`` is 1, when given)."""
        if mask is not None:
            allowed = np.flatnonzero(np.asarray(mask))
            if len(allowed) == 0:
                raise InvalidArgument("sample: the mask allows no action")
            return self.start + int(self._rng.choice(allowed))
        return self.start + int(self._rng.integers(self.n))

    def contains(self, x: Any) -> bool:
        """Whether ``x`` is an element."""
        try:
            v = operator.index(x)
        except TypeError:
            return False
        return self.start <= v < self.start + self.n

    __contains__ = contains

    def __repr__(self) -> str:
        return f"Discrete({self.n})" if self.start == 0 else f"Discrete({self.n}, start={self.start})"

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Discrete) and (self.n, self.start) == (other.n, other.start)


class Box:
    """A box in R^n with componentwise bounds (Gymnasium's ``spaces.Box``)."""

    def __init__(self, low, high, seed: Optional[int] = None):
        self.low = np.asarray(low, dtype=np.float64)
        self.high = np.asarray(high, dtype=np.float64)
        self.shape = self.low.shape
        self.dtype = np.dtype(np.float64)
        self._rng = np.random.default_rng(seed)

    def seed(self, seed: Optional[int] = None) -> None:
        """Reseeds ``sample``."""
        self._rng = np.random.default_rng(seed)

    def sample(self) -> np.ndarray:
        """A point: uniform within the bounds (on [-1, 1) along an unbounded axis)."""
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, 1.0)
        return self._rng.uniform(lo, hi)

    def contains(self, x: Any) -> bool:
        """Whether ``x`` lies in the box."""
        a = np.asarray(x, dtype=np.float64)
        return a.shape == self.shape and bool(np.all(a >= self.low) and np.all(a <= self.high))

    __contains__ = contains

    def __repr__(self) -> str:
        return f"Box({self.low}, {self.high}, {self.shape})"


class _DiscreteEnv:
    """What MdpEnv and SimulatorEnv share: Gymnasium's reset/step over a compiled core."""

    metadata = {"render_modes": []}
    render_mode = None

    def _setup(self, core, state_names, action_names) -> None:
        self.core = core
        self._state_names = state_names
        self.observation_space = Discrete(len(state_names))
        self.action_space = Discrete(len(action_names))
        self.rng: Optional[Rng] = None
        self.spec = None

    @property
    def unwrapped(self):
        """The environment itself (there are no wrappers)."""
        return self

    @property
    def max_episode_steps(self) -> Optional[int]:
        """The episode step limit (None: no limit)."""
        n = self.core.max_episode_steps
        return None if n == 0 else n

    def actions(self, state: int) -> list:
        """The action indices available in ``state`` (empty if it is terminal), in row order."""
        return self.core.actions(int(state))

    def action_mask(self, state: int) -> np.ndarray:
        """An int8 array, 1 for each action available in ``state``."""
        mask = np.zeros(self.action_space.n, dtype=np.int8)
        mask[self.core.actions(int(state))] = 1
        return mask

    def _info(self, obs: int) -> dict:
        return {"action_mask": self.action_mask(obs), "state_name": self._state_names[obs]}

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts an episode (from ``options['state']`` when given). Returns (obs, info)."""
        if seed is not None:
            self.rng = Rng(int(seed))
        elif self.rng is None:
            self.rng = Rng(_fresh_seed())
        if options and "state" in options:
            obs = self.core.reset_to(int(options["state"]), self.rng)
        else:
            obs = self.core.reset(self.rng)
        return obs, self._info(obs)

    def step(self, action):
        """Applies ``action`` (an action index). Returns (obs, reward, terminated, truncated,
        info). Raises InvalidArgument before reset, after the episode ended, or for an action
        the state lacks."""
        try:
            a = operator.index(action)
        except TypeError:
            raise InvalidArgument(
                f"step: an action is an integer index, got {type(action).__name__}") from None
        if self.rng is None:
            raise InvalidArgument("step() needs a running episode: call reset() first")
        obs, reward, terminated, truncated = self.core.step_action(a, self.rng)
        return obs, reward, terminated, truncated, self._info(obs)

    def close(self) -> None:
        """Nothing to release (Gymnasium API)."""


class MdpEnv(_DiscreteEnv):
    """A finite model as a Gymnasium-style environment, sampled in O(1) per step.

    Observations are state indices (``observation_space = Discrete(S)``); actions are action
    indices into ``mdp.action_names`` (``action_space = Discrete(A)``). A state may lack some
    actions: ``info['action_mask']`` (int8, one per action) says which it has, and stepping an
    unavailable action raises InvalidArgument. An episode ``terminated`` when it reaches a
    terminal state (its value is 0) and is ``truncated`` after ``max_episode_steps`` steps
    (None: no limit). Every random draw comes from ``self.rng`` (an mdplab.Rng), reseeded by
    ``reset(seed=...)``: a seed gives the same episodes as the library's runs. The model's start
    distribution is used (uniform over non-terminal states when it has none).
    """

    def __init__(self, mdp: Mdp, max_episode_steps: Optional[int] = None):
        if not isinstance(mdp, Mdp):
            raise InvalidArgument(f"MdpEnv: expected an mdplab.Mdp, got {type(mdp).__name__}")
        limit = 0 if max_episode_steps is None else int(max_episode_steps)
        if limit < 0:
            raise InvalidArgument("max_episode_steps must be positive (or None for no limit)")
        self.mdp = mdp
        self._setup(_core._MdpEnv(mdp, limit), mdp.state_names, mdp.action_names)
        r = np.asarray(mdp.nonzero_rewards)
        self.reward_range = (float(r.min()), float(r.max())) if len(r) else (0.0, 0.0)

    def __repr__(self) -> str:
        return f"<mdplab.MdpEnv {self.mdp.name!r}: {self.mdp.num_states} states>"


class SimulatorEnv(_DiscreteEnv):
    """A simulator with a hidden continuous state, observed through a grid of cells, as a
    Gymnasium-style environment: ``'cartpole'`` (the tabular cart-pole, ``bins`` cells per
    variable, 200-step episodes), ``'pendulum-balance'`` and ``'pendulum-swingup'`` (the
    cart-pendulum tasks of docs/pendulum.md, simulated, not their learned models). Observations
    are cell indices; the last cell is the failure, a terminal observation. Same API and
    seeding as MdpEnv; there is no model, so ``mdp`` is None."""

    def __init__(self, name: str, max_episode_steps: Optional[int] = None, bins: int = 6):
        limit = 0 if max_episode_steps is None else int(max_episode_steps)
        if limit < 0:
            raise InvalidArgument("max_episode_steps must be positive (or None for the default)")
        core = _core._SimEnv(str(name), limit, int(bins))
        self.mdp = None
        self.name = core.name
        self.discount = core.discount
        self._setup(core, core.state_names, core.action_names)
        self.reward_range = (-float("inf"), float("inf"))

    def __repr__(self) -> str:
        return f"<mdplab.SimulatorEnv {self.name!r}: {self.observation_space.n} observations>"


class VectorEnv:
    """A continuous-observation task (the registry of ``mdplab.vector_envs()``: cart-pole,
    mountain car, the pendulum tasks) with Gymnasium's API: observations are float64 arrays in
    ``observation_space`` (a Box; its ``low``/``high`` are -inf/+inf where unbounded), actions
    are ``0 .. action_space.n - 1``. ``terminated``: the task ended (a failure, the goal);
    ``truncated``: the step limit cut the episode (``max_episode_steps``, None: the task's
    own). Parameters are keyword arguments (``VectorEnv('cartpole', max_steps=200)``). Every
    random draw comes from ``self.rng``, reseeded by ``reset(seed=...)``. Each observation is a
    fresh array (the library reuses its buffer at the next step)."""

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, name: str, max_episode_steps: Optional[int] = None, **params):
        from .problems import spec
        limit = 0 if max_episode_steps is None else int(max_episode_steps)
        if limit < 0:
            raise InvalidArgument("max_episode_steps must be positive (or None for the task's)")
        self.core = _core._VectorEnv(spec(name, **params), limit)
        self.name = self.core.name
        self.discount = self.core.discount
        self.observation_names = self.core.observation_names
        self.action_names = self.core.action_names
        self.observation_space = Box(self.core.observation_low, self.core.observation_high)
        self.scale_low = self.core.scale_low
        self.scale_high = self.core.scale_high
        self.action_space = Discrete(self.core.num_actions)
        self.reward_range = (-float("inf"), float("inf"))
        self.rng: Optional[Rng] = None
        self.spec = None

    @property
    def unwrapped(self) -> "VectorEnv":
        """The environment itself (there are no wrappers)."""
        return self

    @property
    def max_episode_steps(self) -> Optional[int]:
        """The episode step limit (None: no limit)."""
        n = self.core.max_episode_steps
        return None if n == 0 else n

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Starts an episode. Returns (obs, info)."""
        if seed is not None:
            self.rng = Rng(int(seed))
        elif self.rng is None:
            self.rng = Rng(_fresh_seed())
        return self.core.reset(self.rng), {}

    def step(self, action):
        """Applies ``action``. Returns (obs, reward, terminated, truncated, info)."""
        try:
            a = operator.index(action)
        except TypeError:
            raise InvalidArgument(
                f"step: an action is an integer index, got {type(action).__name__}") from None
        if self.rng is None:
            raise InvalidArgument("step() needs a running episode: call reset() first")
        obs, reward, terminated, truncated = self.core.step(a, self.rng)
        return obs, reward, terminated, truncated, {}

    def close(self) -> None:
        """Nothing to release (Gymnasium API)."""

    def __repr__(self) -> str:
        return f"<mdplab.VectorEnv {self.name!r}: observations in R^{self.core.observation_size}>"


def vector_envs() -> list:
    """The continuous-observation tasks: dicts with name, description and parameters."""
    return _core._continuous_list()


def simulators() -> list:
    """The names SimulatorEnv takes."""
    return ["cartpole", "pendulum-balance", "pendulum-swingup"]


def make_env(name: str, max_episode_steps: Optional[int] = None, **params) -> MdpEnv:
    """The environment of problem ``name`` (``mdplab.problems.list()``), built with ``params``.
    For the simulators themselves use ``SimulatorEnv(name)``."""
    from . import problems
    return MdpEnv(problems.make(name, **params), max_episode_steps)


def _param_text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value)
    return str(value)


def _hyper(params: dict) -> dict:
    """Python keyword arguments as the CLI's learner keys: ``lambda_`` is ``lambda``,
    ``dyna_model`` is ``dyna-model``, ``initial_value`` is ``initial-value``."""
    return {k.rstrip("_").replace("_", "-"): _param_text(v) for k, v in params.items()}


def _settings(params: dict) -> dict:
    """Python keyword arguments as a vector learner's settings, as text; the keys are kept as
    written (the core matches ``lambda_`` to ``lambda``, ``initial_value`` to
    ``initial-value``, and names the keyword in its messages)."""
    return {k: _param_text(v) for k, v in params.items()}


class Learner:
    """A model-free tabular learner (``mdplab.learners()``) over an MdpEnv or a SimulatorEnv,
    driven a step at a time::

        obs, info = env.reset(seed=1)
        learner.start_episode(obs)
        while True:
            a = learner.act()
            obs, r, terminated, truncated, info = env.step(a)
            learner.observe(a, r, obs, terminated, truncated)
            if terminated or truncated:
                break
        learner.end_episode()

    Actions are action indices, as the environment takes them. Hyper-parameters are keyword
    arguments with the CLI's names and syntax (``alpha=0.5``, ``epsilon='glie:b=100'``); a
    parameter the algorithm does not use is refused. ``rng`` is the generator the learner draws
    from (default: ``Rng(seed)``); pass ``env.rng`` to share one stream, as the library's runs
    do. ``policy`` (prediction only): 'uniform', 'optimal', 'first' or a policy file; on a
    SimulatorEnv (no model, so no exact optimum and no states to name in a file) 'uniform' or
    'first'. On a SimulatorEnv the learner's states are the simulator's cells (observations).
    """

    def __init__(self, env, algorithm: str, *, rng: Optional[Rng] = None, seed: int = 0,
                 policy: str = "uniform", steps_clock: bool = False, **params):
        if not isinstance(env, (MdpEnv, SimulatorEnv)):
            raise InvalidArgument(
                f"Learner: expected an mdplab.MdpEnv or SimulatorEnv, got {type(env).__name__}"
                + (" (on a continuous task use mdplab.VectorLearner)"
                   if isinstance(env, VectorEnv) else ""))
        self.env = env
        self.rng = rng if rng is not None else Rng(int(seed))
        self.core = _core.Learner(env.core, algorithm,
                                  _hyper(params), policy,
                                  steps_clock)

    @property
    def algorithm(self) -> str:
        """The algorithm's name."""
        return self.core.algorithm

    @property
    def kind(self) -> str:
        """'control' or 'prediction'."""
        return self.core.kind

    def exploring_start(self) -> Optional[int]:
        """Exploring starts (mc-es): the state the next episode must start in (give it to
        ``env.reset(options={'state': s})``), or None."""
        return self.core.exploring_start(self.rng)

    def start_episode(self, state: int) -> None:
        """Starts an episode in ``state`` (the environment's first observation)."""
        self.core.start_episode(int(state))

    def act(self) -> int:
        """The action index to take in the current state."""
        s = self.core.state
        return self.env.core.actions(s)[self.core.act(self.rng)]

    def observe(self, action: int, reward: float, next_state: int, terminated: bool,
                truncated: bool) -> None:
        """Learns from the step just taken with ``action`` from the current state."""
        acts = self.env.core.actions(self.core.state)
        try:
            position = acts.index(operator.index(action))
        except ValueError:
            raise InvalidArgument(f"observe: action {action} is not available in the current "
                                  f"state") from None
        self.core.observe(position, float(reward), int(next_state), bool(terminated),
                          bool(truncated), self.rng)

    def end_episode(self) -> None:
        """Ends the episode (Monte Carlo returns, n-step tails)."""
        self.core.end_episode()

    def run_episode(self, max_steps: int = 0):
        """One whole episode in C++ on ``self.env`` (GIL released), drawing from ``self.rng``:
        returns (return, length, terminated, truncated)."""
        return self.core.run_episode(self.rng, int(max_steps))

    def train(self, episodes: int, max_steps: int = 0) -> np.ndarray:
        """Runs ``episodes`` episodes; returns their undiscounted returns."""
        return np.array([self.run_episode(max_steps)[0] for _ in range(int(episodes))])

    @property
    def episodes(self) -> int:
        """Episodes completed."""
        return self.core.episodes

    @property
    def steps(self) -> int:
        """Steps of the completed episodes."""
        return self.core.steps

    def state_values(self) -> np.ndarray:
        """V per state (max_a Q for control)."""
        return self.core.state_values()

    def action_values(self) -> np.ndarray:
        """Q per state–action row (control; empty for prediction)."""
        return self.core.action_values()

    def greedy_policy(self) -> np.ndarray:
        """The greedy action index per state (-1 in terminal states)."""
        pos = self.core.greedy_actions()
        out = np.full(len(pos), -1, dtype=np.int64)
        if self.env.mdp is None:  # a simulator: positions index each observation's actions
            for s, p in enumerate(pos):
                if p >= 0:
                    out[s] = self.env.core.actions(s)[p]
            return out
        table_rows = np.asarray(self.env.mdp.state_rows)
        acts = np.asarray(self.env.mdp.row_actions)
        ok = pos >= 0
        out[ok] = acts[table_rows[:-1][ok] + pos[ok]]
        return out


class VectorLearner:
    """An approximate control learner (``mdplab.vector_learners()``: sarsa-linear,
    true-online-sarsa, q-learning-linear, dqn, ...) over a VectorEnv, driven a step at a
    time::

        env = mdplab.VectorEnv("mountain-car")
        env.rng = mdplab.Rng(seed, 0)
        learner = mdplab.VectorLearner(env, "sarsa-linear", rng=env.rng, alpha=0.5)
        obs, info = env.reset()
        learner.start_episode(obs)
        while True:
            a = learner.act()
            obs, r, terminated, truncated, info = env.step(a)
            learner.observe(a, r, obs, terminated, truncated)
            if terminated or truncated:
                break
        learner.end_episode()

    Settings are keyword arguments (``features='fourier:order=3'``, ``alpha=0.3``,
    ``batch_size=64``; ``lambda_`` for ``lambda``) or part of the spec
    (``'sarsa-linear:alpha=0.3'``); one the algorithm does not read is refused. The learner
    draws its initial weights from ``rng`` when it is made, then its exploration; with
    ``rng=env.rng`` made as ``Rng(seed, i)`` and no reseeding reset, the loop above is run i of
    ``mdplab.learn(..., seed=seed)`` exactly. ``observe`` takes the action ``act`` returned
    (the on-policy learners' updates depend on it).
    """

    def __init__(self, env: VectorEnv, algorithm: str, *, rng: Optional[Rng] = None,
                 seed: int = 0, **params):
        if not isinstance(env, VectorEnv):
            raise InvalidArgument(
                f"VectorLearner: expected an mdplab.VectorEnv, got {type(env).__name__}"
                + (" (on a finite model use mdplab.Learner)"
                   if isinstance(env, (MdpEnv, SimulatorEnv)) else ""))
        self.env = env
        self.rng = rng if rng is not None else Rng(int(seed))
        self.core = _core._VectorLearner(env.core, str(algorithm), _settings(params), self.rng)

    @property
    def algorithm(self) -> str:
        """The algorithm's name."""
        return self.core.algorithm

    @property
    def settings(self) -> dict:
        """Every setting the algorithm reads, as text (the defaults where none was given)."""
        return self.core.settings

    @property
    def num_actions(self) -> int:
        """Number of actions."""
        return self.core.num_actions

    @property
    def in_episode(self) -> bool:
        """Whether an episode is under way (start_episode called, end_episode not yet)."""
        return self.core.in_episode

    @property
    def episodes(self) -> int:
        """Episodes completed."""
        return self.core.episodes

    @property
    def steps(self) -> int:
        """Steps observed."""
        return self.core.steps

    @property
    def updates(self) -> int:
        """Gradient (or fitting) updates made so far."""
        return self.core.updates

    def start_episode(self, observation) -> None:
        """Starts an episode in ``observation`` (the environment's first)."""
        self.core.start_episode(observation)

    def act(self) -> int:
        """The action to take in the current observation (the behaviour policy, e.g.
        epsilon-greedy), drawing from ``self.rng``."""
        return self.core.act(self.rng)

    def observe(self, action: int, reward: float, next_observation, terminated: bool,
                truncated: bool) -> None:
        """Learns from the step just taken with ``action`` (the one ``act`` returned)."""
        self.core.observe(operator.index(action), float(reward), next_observation,
                          bool(terminated), bool(truncated), self.rng)

    def end_episode(self) -> None:
        """Ends the episode (after a terminated or truncated step): n-step tails, Monte Carlo
        updates."""
        self.core.end_episode()

    def run_episode(self, max_steps: int = 0):
        """One whole episode in C++ on ``self.env`` (GIL released), drawing from ``self.rng``:
        returns (return, length, terminated, truncated)."""
        return self.core.run_episode(self.rng, int(max_steps))

    def train(self, episodes: int, max_steps: int = 0) -> np.ndarray:
        """Runs ``episodes`` episodes; returns their undiscounted returns."""
        return np.array([self.run_episode(max_steps)[0] for _ in range(int(episodes))])

    def action_values(self, observation) -> np.ndarray:
        """The estimated action values q(observation, .), one per action."""
        return self.core.action_values(observation)

    def greedy_action(self, observation) -> int:
        """The greedy action in ``observation`` (ties to the lowest index)."""
        return self.core.greedy_action(observation)

    def evaluate(self, episodes: int = 10, rng: Optional[Rng] = None) -> dict:
        """Flies the greedy policy for ``episodes`` episodes on a copy of the task (GIL
        released), drawing from ``rng`` (default: a fresh ``Rng(0)``): a dict with episodes,
        mean_return, ci95, mean_length, terminated_rate (fraction that terminated) and
        success_rate (by the task: reached the goal on mountain car, lasted without failing on
        cart-pole and the balance; NaN where the task has no such notion)."""
        return self.core.evaluate(int(episodes), rng if rng is not None else Rng(0))

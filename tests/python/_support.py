"""Shared helpers of the Python tests: independent references written with numpy alone."""

import itertools
import os

import numpy as np


def dense_model(m):
    """(P, r, terminal) of an mdplab.Mdp as dense numpy arrays: P[s, a, s'], r[s, a] (NaN where
    s lacks a), read from the model's raw CSR arrays (not from mdplab's own converters)."""
    S, A = m.num_states, m.num_actions
    P = np.zeros((S, A, S))
    r = np.full((S, A), np.nan)
    rows, acts = np.asarray(m.state_rows), np.asarray(m.row_actions)
    nz, nxt = np.asarray(m.row_nonzeros), np.asarray(m.next_states)
    prob, rew = np.asarray(m.probabilities), np.asarray(m.nonzero_rewards)
    for s in range(S):
        for k in range(rows[s], rows[s + 1]):
            a = acts[k]
            sl = slice(nz[k], nz[k + 1])
            P[s, a, nxt[sl]] = prob[sl]
            r[s, a] = float(np.dot(prob[sl], rew[sl]))
    return P, r, rows[:-1] == rows[1:]


def policy_value(P, r, gamma, policy):
    """v_pi by a dense linear solve of (I - gamma P_pi) v = r_pi (terminal states: v = 0)."""
    S = P.shape[0]
    Ppi = np.zeros((S, S))
    rpi = np.zeros(S)
    for s in range(S):
        if policy[s] >= 0:
            Ppi[s] = P[s, policy[s]]
            rpi[s] = r[s, policy[s]]
    return np.linalg.solve(np.eye(S) - gamma * Ppi, rpi)


def optimal_by_enumeration(P, r, gamma):
    """V* as the elementwise maximum of v_pi over every deterministic policy (a small model)."""
    S = P.shape[0]
    choices = [np.flatnonzero(~np.isnan(r[s])) if not np.all(np.isnan(r[s])) else np.array([-1])
               for s in range(S)]
    best = None
    for pol in itertools.product(*choices):
        v = policy_value(P, r, gamma, np.array(pol))
        best = v if best is None else np.maximum(best, v)
    return best


def cli():
    """The mdplab executable (ctest passes MDPLAB_EXE)."""
    return os.environ.get("MDPLAB_EXE", "")


def source_dir():
    """The repository (ctest passes MDPLAB_SOURCE_DIR)."""
    return os.environ.get("MDPLAB_SOURCE_DIR",
                          os.path.dirname(os.path.dirname(os.path.dirname(__file__))))

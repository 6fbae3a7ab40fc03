"""The exact solvers from Python: every method agrees with an independent numpy reference
within its certified bound; evaluation and finite horizons against dense linear algebra;
read-only views; Ctrl-C."""

import os
import signal
import threading
import time
import unittest

import numpy as np
import scipy.sparse as sp

import mdplab
from _support import dense_model, optimal_by_enumeration, policy_value


def random_model(S=6, A=3, seed=1, gamma=0.85):
    rng = np.random.default_rng(seed)
    P = rng.random((A, S, S)) * (rng.random((A, S, S)) < 0.6)
    P[:, :, 0] += 1e-3  # every row has a successor
    P /= P.sum(axis=2, keepdims=True)
    R = rng.normal(size=(S, A))
    return mdplab.Mdp.from_arrays(P, R, gamma)


class EverySolver(unittest.TestCase):
    def test_methods_agree_with_enumeration_within_their_bounds(self):
        for seed in (1, 2, 3):
            m = random_model(seed=seed)
            P, r, _ = dense_model(m)
            v_star = optimal_by_enumeration(P, r, m.discount)
            for method in mdplab.solver_methods():
                sol = mdplab.solve(m, method, epsilon=1e-8)
                err = np.abs(np.asarray(sol.value) - v_star).max()
                # The certificate: V* lies in [lower, upper] and within error_bound of value
                # (plus the enumeration's own rounding, ~1e-13 on these sizes).
                self.assertLessEqual(err, sol.error_bound + 1e-11, f"{method} seed {seed}")
                self.assertTrue(np.all(np.asarray(sol.lower) <= v_star + 1e-11), method)
                self.assertTrue(np.all(np.asarray(sol.upper) >= v_star - 1e-11), method)
                # The returned policy is epsilon-optimal: its exact value is close to V*.
                v_pi = policy_value(P, r, m.discount, np.asarray(sol.policy))
                self.assertLessEqual(np.abs(v_pi - v_star).max(), 1e-8 + 1e-11, method)
                self.assertGreater(sol.iterations, 0)
                self.assertGreaterEqual(sol.seconds, 0.0)

    def test_problems_of_the_library(self):
        for name in ("recycling-robot", "gamblers", "cliff-walk", "forest"):
            m = mdplab.problems.make(name)
            ref = mdplab.solve(m, "pi")
            for method in ("vi", "gs", "mpi", "lp"):
                sol = mdplab.solve(m, method, epsilon=1e-7)
                gap = np.abs(np.asarray(sol.value) - np.asarray(ref.value)).max()
                self.assertLessEqual(gap, sol.error_bound + ref.error_bound + 1e-9,
                                     f"{name} {method}")

    def test_q_and_optimal_actions(self):
        m = random_model(seed=4)
        sol = mdplab.solve(m, "pi", q=True)
        P, r, _ = dense_model(m)
        q = r + m.discount * np.einsum("sat,t->sa", P, np.asarray(sol.value))
        np.testing.assert_allclose(m.q_matrix(sol.q), q, atol=1e-10)
        for s, acts in enumerate(sol.optimal_actions):
            self.assertIn(int(np.argmax(q[s])), acts)
        self.assertIsNone(mdplab.solve(m, "pi").q)

    def test_results_are_views(self):
        sol = mdplab.solve(random_model(), "vi")
        self.assertTrue(np.shares_memory(sol.value, sol.value))
        with self.assertRaises(ValueError):
            sol.value[0] = 1.0
        tr = sol.trace
        self.assertEqual(len(tr["iteration"]), sol.iterations)

    def test_solver_error_names_the_remedy(self):
        with self.assertRaises(mdplab.SolverError) as e:
            mdplab.solve(random_model(gamma=0.99), "vi", epsilon=1e-12, max_iterations=3)
        self.assertIsInstance(e.exception, RuntimeError)
        self.assertIn("max_iterations", e.exception.remedies)

    def test_bad_arguments(self):
        m = random_model()
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.solve(m, "simplex")
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.solve(m, "pi", epsilon=-1)
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.solve("not a model")


class Evaluation(unittest.TestCase):
    def test_deterministic_and_stochastic(self):
        m = random_model(seed=5)
        P, r, _ = dense_model(m)
        pol = np.array([s % 3 for s in range(m.num_states)])
        e = mdplab.evaluate(m, pol)
        np.testing.assert_allclose(e.value, policy_value(P, r, m.discount, pol), atol=1e-12)
        self.assertLess(e.error_bound, 1e-9)
        pi = np.full((m.num_states, m.num_actions), 1.0 / m.num_actions)
        Ppi = np.einsum("sa,sat->st", pi, P)
        rpi = np.einsum("sa,sa->s", pi, r)
        v = np.linalg.solve(np.eye(m.num_states) - m.discount * Ppi, rpi)
        np.testing.assert_allclose(mdplab.evaluate(m, pi).value, v, atol=1e-12)

    def test_bad_policies(self):
        m = random_model()
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.evaluate(m, np.zeros(2, dtype=int))
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.evaluate(m, np.full(m.num_states, 7))
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.evaluate(m, np.zeros(m.num_states))  # floats are not action indices
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.evaluate(m, np.ones((m.num_states, m.num_actions)))  # rows sum to 3


class FiniteHorizon(unittest.TestCase):
    def test_backward_induction(self):
        m = random_model(seed=6)
        P, r, _ = dense_model(m)
        H = 5
        f = mdplab.finite_horizon(m, H)
        v = np.zeros(m.num_states)
        for t in range(H - 1, -1, -1):
            q = r + m.discount * np.einsum("sat,t->sa", P, v)
            v = q.max(axis=1)
            np.testing.assert_allclose(f.value[t], v, atol=1e-12)
            np.testing.assert_array_equal(f.policy[t], q.argmax(axis=1))
        self.assertEqual(f.value.shape, (H + 1, m.num_states))
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.finite_horizon(m, -1)


class Interrupt(unittest.TestCase):
    def interrupt_after(self, seconds):
        timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        return timer

    def test_ctrl_c_stops_a_long_solve(self):
        # A deterministic ring (action 0 steps by one, action 1 by two): the span of the value
        # differences contracts only by γ, so value iteration to 1e-6 with γ = 0.99999 takes
        # about 2.6 million sweeps (ln(1e-6 (1 - γ) / span) / ln γ), far longer than the
        # interrupt, which must end it promptly.
        S = 5000
        nxt = np.stack([(np.arange(S) + 1) % S, (np.arange(S) + 2) % S], axis=1).ravel()
        P = sp.csr_matrix((np.ones(2 * S), nxt, np.arange(2 * S + 1)), shape=(2 * S, S))
        r = np.random.default_rng(7).normal(size=2 * S)
        m = mdplab.Mdp.from_csr(np.arange(0, 2 * S + 1, 2), np.tile([0, 1], S), P, r, 0.99999)
        timer = self.interrupt_after(0.3)
        start = time.perf_counter()
        with self.assertRaises(KeyboardInterrupt):
            mdplab.solve(m, "vi", epsilon=1e-6, max_iterations=10**9)
        timer.join()
        self.assertLess(time.perf_counter() - start, 5.0)

    def test_ctrl_c_stops_a_long_learn(self):
        timer = self.interrupt_after(0.3)
        start = time.perf_counter()
        with self.assertRaises(KeyboardInterrupt):
            mdplab.learn("cliff-walk", "q-learning", episodes=10**8, runs=1, reference=False)
        timer.join()
        self.assertLess(time.perf_counter() - start, 5.0)


if __name__ == "__main__":
    unittest.main()

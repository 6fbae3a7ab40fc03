"""pymdptoolbox's docstring examples through mdplab.mdptoolbox, held to their exact V*:
computed here by enumerating every deterministic policy and solving its linear system with
numpy (forest and small are tiny), or in closed form. pymdptoolbox itself is not installed;
the examples' settings are those of its docstrings (forest() with discount 0.9 or 0.96,
small(), rand(...))."""

import unittest

import numpy as np
import scipy.sparse as sp

import mdplab.mdptoolbox as mdptoolbox
from mdplab.mdptoolbox import example, mdp
from _support import optimal_by_enumeration, policy_value


def dense(P, R):
    """P[s, a, s'] and r[s, a] from pymdptoolbox's layouts, written independently."""
    P = np.stack([np.asarray(p.todense()) if sp.issparse(p) else np.asarray(p) for p in P])
    A, S, _ = P.shape
    R = np.asarray(R, dtype=float)
    if R.shape == (A, S, S):
        r = np.einsum("ast,ast->sa", P, R)
    elif R.shape == (S,):
        r = np.repeat(R[:, None], A, axis=1)
    else:
        r = R
    return P.transpose(1, 0, 2), r


class Forest(unittest.TestCase):
    def test_forest_matches_its_definition(self):
        P, R = example.forest()
        np.testing.assert_array_equal(P[0], [[0.1, 0.9, 0], [0.1, 0, 0.9], [0.1, 0, 0.9]])
        np.testing.assert_array_equal(P[1], [[1, 0, 0], [1, 0, 0], [1, 0, 0]])
        np.testing.assert_array_equal(R, [[0, 0], [0, 1], [4, 2]])

    def test_closed_form_of_waiting(self):
        # With discount 0.9, waiting everywhere is optimal (the docstring's policy (0, 0, 0));
        # its values solve v2 = 4 + 0.9 (0.1 v0 + 0.9 v2), v1 = 0.9 (0.1 v0 + 0.9 v2),
        # v0 = 0.9 (0.1 v0 + 0.9 v1): v = (26.244, 29.484, 33.484), the docstring's values.
        pi = mdp.PolicyIteration(*example.forest(), 0.9)
        pi.run()
        np.testing.assert_allclose(pi.V, (26.244, 29.484, 33.484), atol=1e-9)
        self.assertEqual(pi.policy, (0, 0, 0))

    def test_every_solver_on_the_docstring_settings_reaches_exact_v_star(self):
        for discount in (0.9, 0.96):
            P, R = example.forest()
            Pd, r = dense(P, R)
            v_star = optimal_by_enumeration(Pd, r, discount)
            for cls in (mdp.ValueIteration, mdp.ValueIterationGS, mdp.PolicyIteration,
                        mdp.PolicyIterationModified, mdp.LP):
                solver = cls(P, R, discount)
                solver.run()
                self.assertIsInstance(solver.V, tuple)
                self.assertIsInstance(solver.policy, tuple)
                # Certified to ~1e-9 of the value scale (4 / (1 - γ) = 100): within 1e-6.
                np.testing.assert_allclose(solver.V, v_star, atol=1e-6,
                                           err_msg=f"{cls.__name__} γ={discount}")
                self.assertLessEqual(solver.error_bound, 1e-6)
                self.assertEqual(solver.policy, (0, 0, 0))
                self.assertGreater(solver.iter, 0)
                self.assertGreaterEqual(solver.time, 0.0)

    def test_sparse_forest(self):
        P, R = example.forest(S=10, is_sparse=True)
        self.assertTrue(all(sp.issparse(p) for p in P))
        vi = mdp.ValueIteration(P, R, 0.96)
        vi.run()
        Pd, r = dense(P, R)
        pi = mdp.PolicyIteration(P, R, 0.96)
        pi.run()
        np.testing.assert_allclose(vi.V, pi.V, atol=1e-6)
        np.testing.assert_allclose(pi.V, policy_value(Pd, r, 0.96, np.array(pi.policy)),
                                   atol=1e-9)

    def test_finite_horizon(self):
        P, R = example.forest()
        fh = mdp.FiniteHorizon(P, R, 0.9, 3)
        fh.run()
        Pd, r = dense(P, R)
        v = np.zeros(3)
        V = [v]
        pol = []
        for _ in range(3):
            q = r + 0.9 * Pd @ v
            v = q.max(axis=1)
            V.insert(0, v)
            pol.insert(0, q.argmax(axis=1))
        np.testing.assert_allclose(fh.V, np.array(V).T, atol=1e-12)
        np.testing.assert_array_equal(fh.policy, np.array(pol).T)
        self.assertEqual(fh.V.shape, (3, 4))
        # By hand: one stage left, V = max_a r = (0, 1, 4).
        np.testing.assert_allclose(fh.V[:, 2], [0, 1, 4])

    def test_relative_value_iteration_gain(self):
        # The optimal gain of forest(): waiting everywhere; its stationary distribution is
        # (0.1, 0.09, 0.81) (fires return to 0 w.p. 0.1), so g = 4 · 0.81 = 3.24.
        rvi = mdp.RelativeValueIteration(*example.forest())
        rvi.run()
        self.assertAlmostEqual(rvi.average_reward, 3.24, places=8)
        self.assertLessEqual(rvi.gain_lower, 3.24 + 1e-12)
        self.assertGreaterEqual(rvi.gain_upper, 3.24 - 1e-12)
        self.assertEqual(rvi.policy, (0, 0, 0))


class Small(unittest.TestCase):
    def test_small(self):
        P, R = example.small()
        Pd, r = dense(P, R)
        v_star = optimal_by_enumeration(Pd, r, 0.9)
        vi = mdp.ValueIteration(P, R, 0.9)
        vi.run()
        np.testing.assert_allclose(vi.V, v_star, atol=1e-7)
        self.assertEqual(vi.policy, tuple(int(a) for a in np.argmax(
            r + 0.9 * Pd @ v_star, axis=1)))


class Rand(unittest.TestCase):
    def test_rand_models_solve_to_v_star(self):
        np.random.seed(0)
        P, R = example.rand(5, 3)
        self.assertEqual(P.shape, (3, 5, 5))
        np.testing.assert_allclose(P.sum(axis=2), 1.0)
        Pd, r = dense(P, R)
        v_star = optimal_by_enumeration(Pd, r, 0.9)
        for cls in (mdp.PolicyIteration, mdp.ValueIteration, mdp.LP):
            s = cls(P, R, 0.9)
            s.run()
            np.testing.assert_allclose(s.V, v_star, atol=1e-7, err_msg=cls.__name__)
        Ps, Rs = example.rand(6, 2, is_sparse=True)
        pi = mdp.PolicyIteration(Ps, Rs, 0.9)
        pi.run()
        Pd, r = dense(Ps, [x.toarray() for x in Rs])
        np.testing.assert_allclose(pi.V, optimal_by_enumeration(Pd, r, 0.9), atol=1e-9)


class QLearning(unittest.TestCase):
    def test_q_learning_approaches_q_star(self):
        np.random.seed(0)
        P, R = example.forest()
        q = mdp.QLearning(P, R, 0.96, n_iter=20000)
        q.run()
        self.assertEqual(q.Q.shape, (3, 2))
        self.assertEqual(q.iter, 20000)
        self.assertEqual(len(q.mean_discrepancy), 200)
        # Q-learning is an estimate. Q*(s, wait) − Q*(s, cut) is 3.0, 5.4 and 8.4 in the three
        # states, far above the learner's noise: over seeds 0–9 every run's greedy policy was
        # (0, 0, 0) and its V within 3.5% of V*; 10% leaves three times that margin.
        Pd, r = dense(P, R)
        v_star = optimal_by_enumeration(Pd, r, 0.96)
        self.assertEqual(q.policy, (0, 0, 0))
        np.testing.assert_allclose(q.V, v_star, rtol=0.1)

    def test_errors(self):
        P, R = example.forest()
        with self.assertRaises(ValueError):
            mdp.ValueIteration(P, R, 1.5)
        with self.assertRaises(ValueError):
            mdp.QLearning(P, R, 0.9, n_iter=10)
        with self.assertRaises(ValueError):
            mdp.ValueIteration(P[:, :2], R, 0.9)
        self.assertIs(mdptoolbox.mdp, mdp)


if __name__ == "__main__":
    unittest.main()

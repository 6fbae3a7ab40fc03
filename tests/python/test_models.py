"""Models from numpy/scipy data, their views, Cassandra round trips, the problem registry,
and the errors bad input gets."""

import os
import tempfile
import unittest

import numpy as np
import scipy.sparse as sp

import mdplab
from _support import dense_model


def forest_arrays(S=3, r1=4.0, r2=2.0, p=0.1):
    # Written out from pymdptoolbox's definition, independently of mdplab.mdptoolbox.example.
    P = np.zeros((2, S, S))
    for s in range(S):
        P[0, s, 0] += p
        P[0, s, min(s + 1, S - 1)] += 1 - p
        P[1, s, 0] = 1.0
    R = np.zeros((S, 2))
    R[S - 1, 0] = r1
    R[1:, 1] = 1.0
    R[S - 1, 1] = r2
    return P, R


class FromArrays(unittest.TestCase):
    def test_layouts_of_P_and_R_give_the_same_model(self):
        P, R = forest_arrays()
        ref = mdplab.Mdp.from_arrays(P, R, 0.9)
        sparse_P = [sp.csr_matrix(P[a]) for a in range(2)]
        R3 = np.stack([np.repeat(R[:, a:a + 1], 3, axis=1) for a in range(2)])
        for PP, RR in [(sparse_P, R), (list(P), R), (P, R3), (P, [sp.csr_matrix(x) for x in R3]),
                       (sparse_P, sp.csr_matrix(R))]:
            m = mdplab.Mdp.from_arrays(PP, RR, 0.9)
            np.testing.assert_array_equal(m.probabilities, ref.probabilities)
            np.testing.assert_array_equal(m.next_states, ref.next_states)
            np.testing.assert_array_equal(m.expected_rewards, ref.expected_rewards)
        per_state = mdplab.Mdp.from_arrays(P, np.array([1.0, 2.0, 3.0]), 0.9)
        np.testing.assert_array_equal(per_state.rewards, [[1, 1], [2, 2], [3, 3]])

    def test_properties(self):
        P, R = forest_arrays()
        m = mdplab.Mdp.from_arrays(P, R, 0.9, state_names=["young", "mid", "old"],
                                   action_names=["wait", "cut"])
        self.assertEqual((m.num_states, m.num_actions, m.num_rows), (3, 2, 6))
        self.assertEqual(m.state_names, ["young", "mid", "old"])
        self.assertEqual(m.action_names, ["wait", "cut"])
        self.assertEqual(m.discount, 0.9)
        T = m.transitions
        self.assertTrue(sp.isspmatrix_csr(T))
        self.assertEqual(T.shape, (6, 3))
        np.testing.assert_allclose(np.asarray(T.sum(axis=1)).ravel(), 1.0)
        # Row k = (s, a) in state-major order: row 2*s + a is P[a][s].
        np.testing.assert_array_equal(T.toarray(), P.transpose(1, 0, 2).reshape(6, 3))
        np.testing.assert_array_equal(m.rewards, R)
        mats = m.transition_matrices()
        for a in range(2):
            np.testing.assert_array_equal(mats[a].toarray(), P[a])

    def test_views_are_read_only_and_not_copies(self):
        m = mdplab.problems.make("forest")
        a, b = m.probabilities, m.probabilities
        self.assertTrue(np.shares_memory(a, b))
        with self.assertRaises(ValueError):
            a[0] = 0.5


class FromCsr(unittest.TestCase):
    def test_per_state_action_sets_and_a_terminal_state(self):
        # State 0 has actions 0 and 1, state 1 only action 1, state 2 is terminal.
        state_rows = [0, 2, 3, 3]
        row_actions = [0, 1, 1]
        P = sp.csr_matrix(np.array([[0.5, 0.5, 0.0], [0.0, 0.0, 1.0], [0.0, 0.2, 0.8]]))
        m = mdplab.Mdp.from_csr(state_rows, row_actions, P, [1.0, 0.0, 2.0], 0.5,
                                action_names=["left", "right"])
        self.assertEqual(list(m.terminal), [False, False, True])
        self.assertEqual(m.num_rows, 3)
        Pd, r, term = dense_model(m)
        self.assertTrue(np.isnan(r[1, 0]))
        np.testing.assert_array_equal(Pd[0, 0], [0.5, 0.5, 0.0])
        # V: state 1 takes 'right': v1 = 2 + 0.5 (0.2 v1) => v1 = 2 / 0.9.
        sol = mdplab.solve(m, "pi")
        v1 = 2 / 0.9
        # From 0, 'left' goes to 0 or 1: v0 = 1 + 0.5 (0.5 v0 + 0.5 v1), so
        # v0 = (1 + 0.25 v1) / 0.75; 'right' ends the episode with 0.
        v0 = max((1 + 0.25 * v1) / 0.75, 0.0)
        np.testing.assert_allclose(sol.value, [v0, v1, 0.0], atol=1e-12)
        self.assertEqual(sol.policy[2], -1)


class Cassandra(unittest.TestCase):
    def test_round_trip_through_a_file(self):
        m = mdplab.problems.make("forest", states=4, p=0.15)
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "forest.mdp")
            mdplab.write_cassandra(m, path)
            back = mdplab.read_cassandra(path)
        for name in ("state_rows", "row_actions", "row_nonzeros", "next_states", "probabilities",
                     "nonzero_rewards"):
            np.testing.assert_array_equal(getattr(back, name), getattr(m, name), err_msg=name)
        self.assertEqual(back.state_names, m.state_names)
        self.assertEqual(back.discount, m.discount)
        def body(text):  # without the comment lines, which name the source
            return [ln for ln in text.splitlines() if not ln.startswith("#")]
        self.assertEqual(body(mdplab.cassandra_text(back)), body(mdplab.cassandra_text(m)))

    def test_round_trip_of_terminal_states_and_per_state_actions(self):
        for name in ("cliff-walk", "recycling-robot"):
            m = mdplab.problems.make(name)
            back = mdplab.parse_cassandra(mdplab.cassandra_text(m))
            for field in ("state_rows", "row_actions", "next_states", "probabilities",
                          "nonzero_rewards", "terminal"):
                np.testing.assert_array_equal(getattr(back, field), getattr(m, field),
                                              err_msg=f"{name} {field}")

    def test_a_model_the_format_cannot_express(self):
        P, R = forest_arrays()
        m = mdplab.Mdp.from_arrays(P, R, 0.9, state_names=["young tree", "mid", "old"])
        with self.assertRaises(mdplab.InvalidArgument):  # a name with a space
            mdplab.cassandra_text(m)

    def test_parse_error_names_file_and_line(self):
        text = "discount: 0.9\nvalues: reward\nstates: 2\nactions: 1\nT: 0 : 0 : 0 0.7\n"
        with self.assertRaises(mdplab.ParseError) as e:
            mdplab.parse_cassandra(text + "T: 0 : 1 : 1 1.0\n", name="bad.mdp")
        self.assertIsInstance(e.exception, ValueError)
        self.assertEqual(e.exception.file, "bad.mdp")
        self.assertGreater(e.exception.line, 0)
        self.assertIn("bad.mdp", str(e.exception))

    def test_missing_file(self):
        with self.assertRaises(mdplab.ParseError):
            mdplab.read_cassandra("/nonexistent/x.mdp")


class Problems(unittest.TestCase):
    def test_list_and_make(self):
        names = mdplab.problems.names()
        self.assertIn("forest", names)
        info = {p["name"]: p for p in mdplab.problems.list()}
        self.assertIn("p", [q["name"] for q in info["forest"]["parameters"]])
        m = mdplab.problems.make("forest", states=5, p=0.2)
        self.assertEqual(m.num_states, 5)
        g = mdplab.problems.grid("gridworld")
        self.assertGreater(g["rows"], 0)
        self.assertIsNone(mdplab.problems.grid("forest"))

    def test_unknown_name_and_key(self):
        with self.assertRaises(mdplab.InvalidArgument) as e:
            mdplab.problems.make("no-such-problem")
        self.assertIn("forest", str(e.exception))  # the known names are listed
        with self.assertRaises(ValueError):
            mdplab.problems.make("forest", colour="red")


class Errors(unittest.TestCase):
    P, R = forest_arrays()

    def expect_model_error(self, P, R, discount=0.9, *words):
        with self.assertRaises(mdplab.ModelError) as e:
            mdplab.Mdp.from_arrays(P, R, discount)
        self.assertIsInstance(e.exception, ValueError)
        self.assertIsInstance(e.exception, mdplab.Error)
        for w in words:
            self.assertIn(w, str(e.exception))
        return str(e.exception)

    def test_bad_shapes(self):
        self.expect_model_error(self.P[0], self.R, 0.9, "(A, S, S)")
        self.expect_model_error(self.P[:, :, :2], self.R, 0.9, "square")
        self.expect_model_error(self.P, np.zeros((4, 2)), 0.9, "R")
        self.expect_model_error(self.P, np.zeros((2, 3, 2)), 0.9, "R")
        self.expect_model_error([self.P[0], self.P[1][:2, :2]], self.R, 0.9)

    def test_bad_probabilities_name_the_state_and_action(self):
        P = self.P.copy()
        P[0, 1, 0] = -0.1
        P[0, 1, 2] = 1.0
        self.expect_model_error(P, self.R, 0.9, "negative", "state 's1'", "action 'a0'")
        P = self.P.copy()
        P[1, 2, 0] = 0.9
        self.expect_model_error(P, self.R, 0.9, "sum", "state 's2'", "action 'a1'")
        P = self.P.copy()
        P[0, 0, 1] = np.nan
        self.expect_model_error(P, self.R, 0.9, "NaN")
        R = self.R.copy()
        R[0, 0] = np.inf
        self.expect_model_error(self.P, R, 0.9, "reward")

    def test_wrong_dtypes_and_values(self):
        self.expect_model_error(self.P.astype(str), self.R, 0.9, "real numbers")
        self.expect_model_error(self.P.astype(complex), self.R, 0.9, "real numbers")
        self.expect_model_error([[[1.0]], [[0.5, 0.5]]], self.R, 0.9)
        self.expect_model_error(self.P, self.R, 1.5, "discount")
        self.expect_model_error(self.P, self.R, "0.9", "discount")
        self.expect_model_error(self.P, self.R, float("nan"), "discount")

    def test_from_csr_refuses_bad_offsets_before_the_library(self):
        P = sp.csr_matrix(np.eye(2))
        with self.assertRaises(mdplab.ModelError):
            mdplab.Mdp.from_csr([0, 5, 2], [0, 0], P, [0.0, 0.0], 0.9)
        with self.assertRaises(mdplab.ModelError):
            mdplab.Mdp.from_csr([0, 1, 2], [0, 0, 0], P, [0.0, 0.0], 0.9)
        with self.assertRaises(mdplab.ModelError):
            mdplab.Mdp.from_csr([0, 1, 2], [0, -1], P, [0.0, 0.0], 0.9)
        with self.assertRaises(mdplab.ModelError):
            mdplab.Mdp.from_csr([0, 1, 2], [0, 0], sp.csr_matrix(np.eye(3)), [0.0, 0.0], 0.9)


if __name__ == "__main__":
    unittest.main()

"""The approximate learners on continuous tasks from Python: mdplab.learn returns the CLI's JSON
for the same options and seed (the real mdplab binary is run here), a VectorLearner driven step
by step from Python reproduces the library's run 0 exactly, the tabular Learner runs on a
SimulatorEnv, and the errors name Python's keywords, not the CLI's flags."""

import os
import signal
import threading
import time
import unittest

import numpy as np

import mdplab
from _support import cli
from test_learn import run_cli, strip


@unittest.skipUnless(cli(), "MDPLAB_EXE is not set (run through ctest)")
class SameAsTheCli(unittest.TestCase):
    def test_vector_learn(self):
        # Small budgets: an untrained mountain car runs to its 200-step limit, so 4 episodes
        # are 800 steps a run.
        cases = [
            (["--problem", "mountain-car", "--algo", "sarsa-linear", "--episodes", "4"],
             ("mountain-car", "sarsa-linear"), {"episodes": 4}),
            (["--problem", "mountain-car", "--algo", "sarsa-lambda-linear:lambda=0.8",
              "--alpha", "0.3", "--features", "tiles:tilings=4,tiles=6", "--episodes", "3",
              "--eval-every", "2", "--eval-episodes", "2"],
             ("mountain-car", "sarsa-lambda-linear:lambda=0.8"),
             {"alpha": 0.3, "features": "tiles:tilings=4,tiles=6", "episodes": 3,
              "eval_every": 2, "eval_episodes": 2}),
            (["--problem", "cartpole", "--algo", "true-online-sarsa", "--lambda", "0.5",
              "--steps", "300", "--max-episode-steps", "100"],
             ("cartpole", "true-online-sarsa"),
             {"lambda_": 0.5, "steps": 300, "max_episode_steps": 100}),
            # A network learner; batch_size is a key with an underscore, a keyword here and
            # part of the spec on the command line.
            (["--problem", "cartpole", "--algo", "dqn:batch_size=16,learning_starts=50",
              "--network", "16", "--steps", "300", "--eval-episodes", "2"],
             ("cartpole", "dqn"),
             {"batch_size": 16, "learning_starts": 50, "network": "16", "steps": 300,
              "eval_episodes": 2}),
        ]
        for args, (problem, algo), kw in cases:
            with self.subTest(algo=algo):
                cli_doc = run_cli("learn", *args, "--runs", "2", "--seed", "5")
                py_doc = mdplab.learn(problem, algo, runs=2, seed=5, raw=True, **kw)
                self.assertEqual(strip(py_doc), strip(cli_doc))
                arrays = mdplab.learn(problem, algo, runs=2, seed=5, **kw)
                self.assertIsInstance(arrays["mean_episode_return"], np.ndarray)
                np.testing.assert_array_equal(arrays["mean_episode_return"],
                                              cli_doc["mean_episode_return"])
                np.testing.assert_array_equal(arrays["per_run"][1]["episode_length"],
                                              cli_doc["per_run"][1]["episode_length"])


class Interrupt(unittest.TestCase):
    def test_ctrl_c_stops_a_long_vector_learn(self):
        # 10^8 cart-pole episodes would take hours; the interrupt must end the call promptly
        # (the runs stop at their next episode boundary, at most 500 steps away).
        timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        start = time.perf_counter()
        with self.assertRaises(KeyboardInterrupt):
            mdplab.learn("cartpole", "sarsa-linear", episodes=10**8, runs=1)
        timer.join()
        self.assertLess(time.perf_counter() - start, 5.0)


class StepByStep(unittest.TestCase):
    def test_a_python_loop_reproduces_run_0(self):
        # run_vector_experiment's run 0 makes its learner with draws from Rng(seed, 0) and then
        # trains on the same generator (resets, exploration, the task's noise); a Python loop
        # that shares one such generator must give the same episodes exactly. Its greedy
        # evaluations draw from another stream, so they do not disturb training.
        seed, episodes = 13, 4
        doc = mdplab.learn("mountain-car", "sarsa-linear", episodes=episodes, runs=1, seed=seed,
                           alpha=0.4, features="tiles:tilings=4,tiles=6")
        env = mdplab.VectorEnv("mountain-car")
        env.rng = mdplab.Rng(seed, 0)
        learner = mdplab.VectorLearner(env, "sarsa-linear", rng=env.rng, alpha=0.4,
                                       features="tiles:tilings=4,tiles=6")
        returns, lengths = [], []
        for _ in range(episodes):
            obs, _ = env.reset()
            learner.start_episode(obs)
            total, n = 0.0, 0
            while True:
                a = learner.act()
                obs, r, term, trunc, _ = env.step(a)
                learner.observe(a, r, obs, term, trunc)
                total += r
                n += 1
                if term or trunc:
                    break
            learner.end_episode()
            returns.append(total)
            lengths.append(n)
        np.testing.assert_array_equal(returns, doc["per_run"][0]["episode_return"])
        np.testing.assert_array_equal(lengths, doc["per_run"][0]["episode_length"])
        self.assertEqual(learner.episodes, episodes)
        self.assertEqual(learner.steps, sum(lengths))
        self.assertEqual(learner.updates, doc["per_run"][0]["updates"])
        self.assertEqual(learner.settings["alpha"], "0.4")

    def test_run_episode_in_cpp_is_the_same_loop(self):
        def train(fast):
            env = mdplab.VectorEnv("cartpole", max_episode_steps=60)
            env.rng = mdplab.Rng(8, 0)
            learner = mdplab.VectorLearner(env, "q-learning-linear", rng=env.rng,
                                           features="fourier:order=2")
            for _ in range(6):
                if fast:
                    learner.run_episode()
                else:
                    obs, _ = env.reset()
                    learner.start_episode(obs)
                    while True:
                        a = learner.act()
                        obs, r, term, trunc, _ = env.step(a)
                        learner.observe(a, r, obs, term, trunc)
                        if term or trunc:
                            break
                    learner.end_episode()
            probe = np.array([0.01, -0.02, 0.03, 0.0])
            return learner.action_values(probe), learner.greedy_action(probe)
        (q_fast, g_fast), (q_slow, g_slow) = train(True), train(False)
        np.testing.assert_array_equal(q_fast, q_slow)
        self.assertEqual(g_fast, g_slow)
        self.assertEqual(g_fast, int(np.argmax(q_fast)))

    def test_a_distilled_network_is_refitted_before_it_is_read(self):
        # distill flies a network fitted to its Q table; the run harness refits it before
        # every greedy evaluation (prepare_evaluation), and so must evaluate, action_values and
        # greedy_action from Python — else they read the table, which distill uses only until
        # its first fit. So a Python loop with run 0's generators must give the final greedy
        # evaluation mdplab.learn reports for run 0 (drawn from Rng(seed, 2^63 + 0)).
        seed, episodes, evals = 4, 6, 3
        settings = dict(bins=4, network="8", fit_steps=300, batch_size=0, optimizer="rprop",
                        max_episode_steps=80)
        doc = mdplab.learn("cartpole", "distill", episodes=episodes, runs=1, seed=seed,
                           eval_episodes=evals, raw=True, **settings)
        final = doc["per_run"][0]["evaluations"][-1]
        env = mdplab.VectorEnv("cartpole", max_episode_steps=80)
        env.rng = mdplab.Rng(seed, 0)
        del settings["max_episode_steps"]
        learner = mdplab.VectorLearner(env, "distill", rng=env.rng, **settings)
        probe = np.array([0.01, -0.02, 0.03, 0.0])
        for k in range(episodes):
            learner.run_episode()
            if k == 2:
                # Reading between episodes refits, and that must not change training.
                learner.action_values(probe)
        g = learner.evaluate(evals, mdplab.Rng(seed, 2**63))
        self.assertEqual(g["mean_return"], final["mean_return"])
        self.assertEqual(g["mean_length"], final["mean_length"])
        # Cart-pole's termination is the pole falling: the episodes that lasted are the successes.
        self.assertEqual(g["terminated_rate"], final["terminated_rate"])
        self.assertEqual(g["termination"], "failure")
        self.assertAlmostEqual(g["success_rate"], 1.0 - g["terminated_rate"], places=12)
        q = learner.action_values(probe)
        self.assertEqual(learner.greedy_action(probe), int(np.argmax(q)))

    def test_protocol_errors(self):
        env = mdplab.VectorEnv("mountain-car")
        learner = mdplab.VectorLearner(env, "sarsa-linear", seed=1)
        with self.assertRaises(mdplab.InvalidArgument):
            learner.act()  # no episode
        obs, _ = env.reset(seed=0)
        with self.assertRaises(mdplab.InvalidArgument):
            learner.start_episode(obs[:1])  # wrong length
        with self.assertRaises(mdplab.InvalidArgument):
            learner.start_episode(np.array([np.nan, 0.0]))
        learner.start_episode(obs)
        a = learner.act()
        with self.assertRaises(mdplab.InvalidArgument):
            learner.act()  # twice without observe
        with self.assertRaises(mdplab.InvalidArgument):
            learner.observe((a + 1) % env.action_space.n, -1.0, obs, False, False)  # not a's
        obs2, r, term, trunc, _ = env.step(a)
        learner.observe(a, r, obs2, term, trunc)
        with self.assertRaises(mdplab.InvalidArgument):
            learner.end_episode()  # the episode has not ended
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.VectorLearner(mdplab.make_env("cliff-walk"), "sarsa-linear")
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.Learner(env, "sarsa")
        with self.assertRaises(mdplab.InvalidArgument):
            mdplab.VectorLearner(env, "sarsa")  # a tabular learner


class SimulatorLearner(unittest.TestCase):
    def test_q_learning_on_a_simulator(self):
        def train(fast):
            env = mdplab.SimulatorEnv("cartpole", max_episode_steps=100)
            env.rng = mdplab.Rng(4, 0)
            learner = mdplab.Learner(env, "q-learning", rng=env.rng, alpha=0.3)
            returns = []
            for _ in range(15):
                if fast:
                    returns.append(learner.run_episode()[0])
                    continue
                obs, info = env.reset()
                learner.start_episode(obs)
                total = 0.0
                while True:
                    a = learner.act()
                    self.assertEqual(info["action_mask"][a], 1)
                    obs, r, term, trunc, info = env.step(a)
                    learner.observe(a, r, obs, term, trunc)
                    total += r
                    if term or trunc:
                        break
                learner.end_episode()
                returns.append(total)
            return returns, learner.action_values(), learner.greedy_policy()
        fast, slow = train(True), train(False)
        np.testing.assert_array_equal(fast[0], slow[0])
        np.testing.assert_array_equal(fast[1], slow[1])
        policy = slow[2]
        env = mdplab.SimulatorEnv("cartpole")
        self.assertEqual(len(policy), env.observation_space.n)
        for s, a in enumerate(policy):
            self.assertEqual(a == -1, not env.actions(s))

    def test_prediction_needs_a_model_for_optimal(self):
        env = mdplab.SimulatorEnv("cartpole")
        learner = mdplab.Learner(env, "td0", policy="uniform")
        self.assertEqual(learner.kind, "prediction")
        with self.assertRaises(mdplab.InvalidArgument) as e:
            mdplab.Learner(env, "td0", policy="optimal")
        self.assertIn("without a model", str(e.exception))


class ErrorsNamePythonKeywords(unittest.TestCase):
    def message(self, f):
        with self.assertRaises(mdplab.InvalidArgument) as e:
            f()
        text = str(e.exception)
        self.assertNotIn("--", text)
        return text

    def test_tabular(self):
        env = mdplab.make_env("cliff-walk")
        text = self.message(lambda: mdplab.Learner(env, "sarsa", lambda_=0.8))
        self.assertIn("sarsa does not use lambda", text)
        text = self.message(lambda: mdplab.learn("cliff-walk", "q-learning", episodes=2, runs=1,
                                                 temperature=2))
        self.assertIn("temperature", text)
        self.assertIn("exploration softmax", text)
        text = self.message(lambda: mdplab.learn("cliff-walk", "q-learning", gamma=1.5,
                                                 episodes=2, runs=1))
        self.assertIn("gamma must be in (0, 1]", text)
        text = self.message(lambda: mdplab.learn("cliff-walk", "mc-first-visit", steps=10))
        self.assertIn("so steps makes no sense for it: give episodes=N", text)
        text = self.message(lambda: mdplab.learn("cliff-walk", "q-learning", episodes=2, runs=1,
                                                 features="fourier:order=2"))
        # features is a setting of the linear prediction learners too, so the refusal names them.
        self.assertIn("q-learning does not use features: only gradient-mc", text)
        text = self.message(lambda: mdplab.learn("cliff-walk", "q-learning", episodes=2, runs=1,
                                                 eval_every=3))
        self.assertIn("eval_every", text)

    def test_vector(self):
        text = self.message(lambda: mdplab.learn("mountain-car", "sarsa-linear", episodes=1,
                                                 runs=1, lambda_=0.5))
        self.assertIn("does not read lambda_", text)
        self.assertIn("it reads features, alpha", text)
        text = self.message(lambda: mdplab.learn("mountain-car", "sarsa-linear:alpha=0.2",
                                                 episodes=1, runs=1, alpha=0.3))
        self.assertIn("is given twice for sarsa-linear", text)
        text = self.message(lambda: mdplab.learn("mountain-car", "sarsa-linear", episodes=1,
                                                 runs=1, gamma=0.9))
        self.assertIn("gamma:", text)
        text = self.message(lambda: mdplab.learn("mountain-car", "sarsa-linear", episodes=1,
                                                 runs=1, reference=False))
        self.assertIn("reference=False", text)
        text = self.message(lambda: mdplab.learn("cliff-walk", "sarsa-linear", episodes=1))
        self.assertIn("continuous tasks: ", text)
        text = self.message(lambda: mdplab.VectorLearner(mdplab.VectorEnv("cartpole"), "dqn",
                                                         batch_sizes=3))
        self.assertIn("batch_sizes", text)
        # A key with underscores is matched as written (dqn's batch_size).
        mdplab.VectorLearner(mdplab.VectorEnv("cartpole"), "dqn", batch_size=8, seed=2)


if __name__ == "__main__":
    unittest.main()

"""The cost of calling mdplab's solvers from Python, as a ratio to the C++ call.

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_overhead.py [--repeat N]

For each model, the same solve is timed twice in the same run: the wall time of the Python call
``mdplab.solve(m, method)`` (argument checks, the GIL released and re-taken, the result object
and its views) and the solver's own wall time ``Solution.seconds``, measured by the C++
stopwatch inside ``mdp::solve`` (what a C++ caller of ``mdp::solve`` pays). The ratio
python / C++ is the overhead; medians over the repetitions. Reading ``sol.value`` (a view) is
included, to show that it costs no copy. Models: the recycling robot (2 states) and the
registry's sparse random MDP with 10^5 states, 4 actions, 8 successors each.
"""

import argparse
import statistics
import time

import numpy as np

import mdplab


def measure(m, method, repeat):
    py, cpp = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        sol = mdplab.solve(m, method, trace=False)
        v = sol.value
        t1 = time.perf_counter()
        py.append(t1 - t0)
        cpp.append(sol.seconds)
        assert np.shares_memory(v, sol.value)
    return statistics.median(py), statistics.median(cpp)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=0, help="repetitions (default 2000 small, 5 large)")
    args = ap.parse_args()
    cases = [("recycling-robot", {}, "pi", args.repeat or 2000),
             ("recycling-robot", {}, "vi", args.repeat or 2000),
             ("random", {"states": 100000}, "pi", args.repeat or 5),
             ("random", {"states": 100000}, "vi", args.repeat or 5)]
    print(f"{'model':<24} {'method':<6} {'python':>12} {'C++ solve':>12} {'ratio':>8}")
    for name, params, method, repeat in cases:
        m = mdplab.problems.make(name, **params)
        py, cpp = measure(m, method, repeat)
        label = f"{name} S={m.num_states}"
        print(f"{label:<24} {method:<6} {py * 1e6:>10.1f}us {cpp * 1e6:>10.1f}us {py / cpp:>8.3f}")


if __name__ == "__main__":
    main()

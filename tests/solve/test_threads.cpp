// Results do not depend on the number of threads: the parallel loops write disjoint outputs,
// reduce with min/max, or sum in fixed blocks.

#include <omp.h>

#include <catch2/catch.hpp>

#include "mdp/solve/policy_evaluation.hpp"
#include "mdp/solve/solver.hpp"
#include "support/random_mdp.hpp"

using namespace mdp;

TEST_CASE("solutions are bit-for-bit the same with one thread and with several",
          "[solve][threads]") {
  // Large enough that the sweeps (>= 2^17 rows + nonzeros) and the vector loops and dot
  // products of BiCGSTAB (>= 2^18 entries) all run in parallel.
  mdptest::RandomMdpSpec spec;
  spec.states = 270'000;
  spec.max_actions = 2;
  spec.vary_actions = false;
  spec.successors = 2;
  spec.discount = 0.9;
  spec.seed = 11;
  const Mdp m = mdptest::random_mdp(spec);
  const int saved = omp_get_max_threads();
  auto run = [&](int threads) {
    omp_set_num_threads(threads);
    SolveOptions o;
    o.epsilon = 1e-3;
    o.record_trace = false;
    std::vector<Solution> out;
    out.push_back(solve(m, SolveMethod::value_iteration, o));
    EvaluationOptions eo;
    eo.method = EvaluationMethod::iterative;
    eo.tolerance = 1e-6;
    Evaluation ev = evaluate_policy(m, uniform_policy(m), eo);
    return std::make_pair(out, ev);
  };
  const auto one = run(1);
  const auto several = run(std::max(2, saved));
  omp_set_num_threads(saved);
  for (std::size_t i = 0; i < one.first.size(); ++i) {
    INFO(to_string(one.first[i].method));
    CHECK(one.first[i].value == several.first[i].value);
    CHECK(one.first[i].policy == several.first[i].policy);
    CHECK(one.first[i].error_bound == several.first[i].error_bound);
    CHECK(one.first[i].iterations == several.first[i].iterations);
  }
  CHECK(one.second.value == several.second.value);
  CHECK(one.second.iterations == several.second.iterations);
  CHECK(one.second.method == EvaluationMethod::iterative);
}

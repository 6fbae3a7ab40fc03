// The uniform-in-cell design with every sample kept: the same model as without the trace, the
// counts are the samples', and the samples do not depend on the number of threads.

#include <omp.h>

#include <catch2/catch.hpp>
#include <map>

#include "mdp/problems/pendulum_model.hpp"
#include "mdp/sysid/sampling_trace.hpp"

using namespace mdp;

namespace {

problems::PendulumTask small_balance() {
  problems::PendulumTask t = problems::PendulumTask::balance();
  t.angle_cells = 5;
  t.velocity_cells = 3;
  t.forces = {-50.0, 0.0, 50.0};
  return t;
}

CellSamplingTrace traced(const problems::PendulumTask& task, ModelLearner& learner, int threads) {
  const int before = omp_get_max_threads();
  omp_set_num_threads(threads);
  CellSamplingOptions o;
  o.samples_per_pair = 12;
  o.seed = 3;
  auto t = trace_uniform_in_cells(learner, problems::pendulum_cell_sampler(task), o);
  omp_set_num_threads(before);
  return t;
}

}  // namespace

TEST_CASE("traced uniform-in-cell sampling learns the same model as the untraced one",
          "[sysid][trace]") {
  const auto task = small_balance();
  ModelLearner learner(task.model_space());
  const CellSamplingTrace t = traced(task, learner, 2);
  const LearnedModel traced_model = learner.build(problems::pendulum_unvisited_policy(task));
  problems::PendulumModelOptions po;
  po.samples = 12;
  po.seed = 3;
  const LearnedModel ref = problems::learn_pendulum_model_uniform(task, po).learned;
  const Mdp& a = traced_model.mdp;
  const Mdp& b = ref.mdp;
  REQUIRE(a.num_rows() == b.num_rows());
  CHECK(std::vector<StateIndex>(a.next_states().begin(), a.next_states().end()) ==
        std::vector<StateIndex>(b.next_states().begin(), b.next_states().end()));
  CHECK(std::vector<double>(a.probabilities().begin(), a.probabilities().end()) ==
        std::vector<double>(b.probabilities().begin(), b.probabilities().end()));
  CHECK(std::vector<double>(a.rewards().begin(), a.rewards().end()) ==
        std::vector<double>(b.rewards().begin(), b.rewards().end()));

  // 15 cells × 3 forces, N = 12 each; the counts are the samples' successors.
  REQUIRE(t.pairs.size() == 45);
  CHECK(t.report.transitions == 45 * 12);
  for (const PairSamples& p : t.pairs) {
    REQUIRE(p.samples.size() == 12);
    std::map<StateIndex, std::int64_t> n;
    std::map<StateIndex, double> sum;
    for (const CellSample& s : p.samples) {
      REQUIRE(s.state.size() == 2);
      // Each state lies in its cell (the controller's lookup of a drawn state is the cell).
      CHECK(task.cell_of({s.state[0], s.state[1]}) == p.cell);
      ++n[s.next];
      sum[s.next] += s.reward;
    }
    const RowIndex k = a.row_begin(p.cell) + p.action;
    for (NonzeroIndex j = a.nz_begin(k); j < a.nz_end(k); ++j) {
      const StateIndex nx = a.next_states()[j];
      CHECK(learner.count(p.cell, p.action, nx) == n[nx]);
      CHECK(a.probabilities()[j] == Approx(static_cast<double>(n[nx]) / 12.0));
      CHECK(a.rewards()[j] == Approx(sum[nx] / static_cast<double>(n[nx])));
    }
  }
}

TEST_CASE("traced samples do not depend on the number of threads", "[sysid][trace]") {
  const auto task = small_balance();
  ModelLearner one(task.model_space()), three(task.model_space());
  const auto a = traced(task, one, 1);
  const auto b = traced(task, three, 3);
  REQUIRE(a.pairs.size() == b.pairs.size());
  for (std::size_t k = 0; k < a.pairs.size(); ++k)
    for (std::size_t i = 0; i < a.pairs[k].samples.size(); ++i) {
      CHECK(a.pairs[k].samples[i].state == b.pairs[k].samples[i].state);
      CHECK(a.pairs[k].samples[i].next == b.pairs[k].samples[i].next);
    }
}

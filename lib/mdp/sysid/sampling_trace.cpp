#include "mdp/sysid/sampling_trace.hpp"

namespace mdp {

namespace {
// The cell a thread drew its last state in. A pair's N samples are drawn by one thread, one
// after the other (sample_state, then step), so `step` knows its cell from this, and each
// pair's list is only ever appended to by the thread that owns the pair.
thread_local StateIndex t_cell = 0;
}  // namespace

CellSamplingTrace trace_uniform_in_cells(ModelLearner& learner, const CellSampler& sampler,
                                         const CellSamplingOptions& options) {
  CellSamplingTrace t;
  std::vector<std::size_t> first(static_cast<std::size_t>(learner.num_states()) + 1, 0);
  for (StateIndex s = 0; s < learner.num_states(); ++s) {
    first[static_cast<std::size_t>(s) + 1] =
        first[static_cast<std::size_t>(s)] + static_cast<std::size_t>(learner.num_actions(s));
    for (int a = 0; a < learner.num_actions(s); ++a) t.pairs.push_back({s, a, {}});
  }
  CellSampler recording;
  recording.dimension = sampler.dimension;
  recording.sample_state = [&sampler](StateIndex cell, Rng& rng, std::span<double> x) {
    sampler.sample_state(cell, rng, x);
    t_cell = cell;
  };
  recording.step = [&sampler, &t, &first](std::span<const double> x, int action, Rng& rng) {
    const SampledStep st = sampler.step(x, action, rng);
    auto& pair =
        t.pairs[first[static_cast<std::size_t>(t_cell)] + static_cast<std::size_t>(action)];
    pair.samples.push_back({std::vector<double>(x.begin(), x.end()), st.reward, st.next});
    return st;
  };
  t.report = sample_uniform_in_cells(learner, recording, options);
  return t;
}

}  // namespace mdp

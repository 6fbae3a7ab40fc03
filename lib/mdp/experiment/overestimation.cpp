#include "mdp/experiment/overestimation.hpp"

#include <algorithm>
#include <vector>

#include "mdp/model/error.hpp"

namespace mdp {

OverestimationMeasure measure_overestimation(const VectorLearner& learner, VectorEnvironment& env,
                                             double gamma, int episodes, Rng& rng,
                                             std::int64_t horizon) {
  if (episodes <= 0 || horizon <= 0)
    throw InvalidArgument("over-estimation: episodes and horizon must be positive");
  const std::int64_t limit = env.max_episode_steps();
  env.set_max_episode_steps(horizon);
  OverestimationMeasure m;
  m.episodes = episodes;
  std::vector<double> q(static_cast<std::size_t>(learner.num_actions()));
  double predicted = 0, obtained = 0, length = 0;
  for (int e = 0; e < episodes; ++e) {
    std::span<const double> s = env.reset(rng);
    learner.action_values(s, q);
    predicted += *std::max_element(q.begin(), q.end());
    double g = 0, discount = 1;
    std::int64_t t = 0;
    for (;;) {
      const VectorStepResult r = env.step(learner.greedy_action(env.observation()), rng);
      g += discount * r.reward;
      discount *= gamma;
      ++t;
      if (r.terminated || r.truncated) break;
    }
    obtained += g;
    length += static_cast<double>(t);
  }
  env.set_max_episode_steps(limit);
  m.predicted = predicted / episodes;
  m.obtained = obtained / episodes;
  m.bias = m.predicted - m.obtained;
  m.mean_length = length / episodes;
  return m;
}

}  // namespace mdp

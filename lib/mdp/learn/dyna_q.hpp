#pragma once
/// @file
/// Tabular Dyna-Q (S&B §8.2): Q-learning plus planning with a learned model.

#include "mdp/learn/tabular.hpp"

namespace mdp {

/// Tabular Dyna-Q (`dyna-q`, S&B §8.2, box "Tabular Dyna-Q"): after every real step, a
/// Q-learning update from it, a model update Model(S,A) ← R, S', and
/// `LearnerConfig::planning_steps` simulated Q-learning updates from pairs drawn uniformly
/// among the states observed so far and the actions taken in them.
///
/// As in the book, the model keeps by default the last outcome observed for each pair, which is
/// exact for deterministic tasks (the Dyna maze) and a one-sample approximation otherwise. With
/// `DynaModel::sample` it keeps every distinct outcome with its count and mean reward, and a
/// planning step draws the outcome with its observed frequency: the maximum-likelihood model,
/// which converges to the true one on a stochastic task (the pendulum's cells).
class DynaQ final : public ControlLearner {
 public:
  /// A learner on `env`.
  DynaQ(const Environment& env, const LearnerConfig& config);
  /// Its catalogue entry (name, source, parameters, factory).
  static const AlgorithmInfo& algorithm();

  /// Number of state–action pairs in the model.
  std::int64_t model_size() const noexcept { return model_pairs_; }

 protected:
  int choose(Rng& rng) override;
  void learn(const Transition& t, Rng& rng) override;

 private:
  struct Outcome {
    double reward = 0.0;
    StateIndex next = 0;
    bool terminal = false;
    bool known = false;
  };
  void q_update(StateIndex s, int a, double reward, StateIndex next, bool terminal, std::int64_t t,
                bool planning);

  struct Seen {  // one distinct outcome of a pair (sample model)
    StateIndex next;
    bool terminal;
    std::int64_t count;
    double reward_sum;
  };
  std::vector<Outcome> model_;               // per slot (last-outcome model)
  std::vector<std::vector<Seen>> outcomes_;  // per slot (sample model)
  std::vector<std::int64_t> samples_;        // per slot: observations (sample model)
  std::vector<StateIndex> observed_;         // states observed so far, in order of discovery
  std::vector<char> state_known_;            // whether each state is in observed_
  std::vector<int> taken_count_;             // distinct actions taken per state
  std::vector<int> taken_;                   // at layout offsets: the actions taken, in order
  std::int64_t model_pairs_ = 0;
};

}  // namespace mdp

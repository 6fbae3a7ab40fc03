#pragma once
/// @file
/// Afterstates (Sutton & Barto §6.8): the situation right after the agent's own move and
/// before the world answers — in a board game, the position after the agent's move and before
/// the opponent's reply. A learner that values afterstates needs the map from (state, action)
/// to afterstate and nothing else about the task; this is the capability an environment offers
/// it. The learner never sees what happens after the afterstate.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mdp/env/mdp_environment.hpp"

namespace mdp {

/// The afterstate of every row of a model: row k (state s, action position a) leads
/// deterministically to afterstate `row_afterstate[k]`, one of `names.size()` afterstates.
/// Two rows sharing an afterstate are promised to have the same consequences (the same
/// distribution of reward and successor) — that is what makes afterstate values well defined.
/// A problem that is not like that (the tank duel's simultaneous moves) may still give a map,
/// and the learner then learns the wrong thing, which is worth showing.
struct AfterstateMap {
  std::vector<std::int64_t> row_afterstate;  ///< per model row, in 0 .. names.size()-1
  std::vector<std::string> names;            ///< one per afterstate
};

/// An environment whose actions have afterstates: what `td0-afterstate` needs.
class AfterstateEnvironment : public Environment {
 public:
  /// Number of afterstates.
  virtual std::int64_t num_afterstates() const noexcept = 0;
  /// The afterstate of taking action position `action` in observation `s`.
  virtual std::int64_t afterstate(StateIndex s, int action) const noexcept = 0;
  /// The name of afterstate `b` (a board, a frame).
  virtual const std::string& afterstate_name(std::int64_t b) const noexcept = 0;
};

/// An `Mdp` with an `AfterstateMap`, as an environment: steps are sampled as by
/// `MdpEnvironment`, and the afterstates come from the map.
class MdpAfterstateEnvironment final : public AfterstateEnvironment {
 public:
  /// The environment of `sampler`'s model with afterstates `map`. Throws `InvalidArgument`
  /// unless the map has one afterstate per row of the model, each in range.
  MdpAfterstateEnvironment(std::shared_ptr<const MdpSampler> sampler,
                           std::shared_ptr<const AfterstateMap> map,
                           std::int64_t max_episode_steps = 0);
  StateIndex num_states() const noexcept override { return inner_.num_states(); }
  std::span<const ActionIndex> actions(StateIndex s) const noexcept override {
    return inner_.actions(s);
  }
  const std::vector<std::string>& state_names() const noexcept override {
    return inner_.state_names();
  }
  const std::vector<std::string>& action_names() const noexcept override {
    return inner_.action_names();
  }
  double discount() const noexcept override { return inner_.discount(); }
  std::string name() const override { return inner_.name(); }
  StateIndex reset(Rng& rng) override { return inner_.reset(rng); }
  StepResult step(int action, Rng& rng) override { return inner_.step(action, rng); }
  StateIndex observation() const noexcept override { return inner_.observation(); }
  std::int64_t max_episode_steps() const noexcept override { return inner_.max_episode_steps(); }
  void set_max_episode_steps(std::int64_t limit) override { inner_.set_max_episode_steps(limit); }
  bool supports_reset_to() const noexcept override { return true; }
  StateIndex reset_to(StateIndex s, Rng& rng) override { return inner_.reset_to(s, rng); }
  const Mdp* model() const noexcept override { return inner_.model(); }
  std::unique_ptr<Environment> clone() const override;
  std::int64_t num_afterstates() const noexcept override {
    return static_cast<std::int64_t>(map_->names.size());
  }
  std::int64_t afterstate(StateIndex s, int action) const noexcept override {
    return map_->row_afterstate[static_cast<std::size_t>(inner_.model()->row_begin(s) + action)];
  }
  const std::string& afterstate_name(std::int64_t b) const noexcept override {
    return map_->names[static_cast<std::size_t>(b)];
  }
  /// The plain environment inside (its sampler, its step count).
  const MdpEnvironment& inner() const noexcept { return inner_; }
  /// The map.
  const std::shared_ptr<const AfterstateMap>& map() const noexcept { return map_; }

 private:
  MdpEnvironment inner_;
  std::shared_ptr<const AfterstateMap> map_;
};

}  // namespace mdp

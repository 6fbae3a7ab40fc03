#pragma once
/// @file
/// A finite `Mdp` as an `Environment`: O(1) sampling of each step from per-row alias tables.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "mdp/env/alias_table.hpp"
#include "mdp/env/environment.hpp"
#include "mdp/model/mdp.hpp"

namespace mdp {

/// The immutable sampling tables of an `Mdp`: one alias table per state–action row and one for
/// the start distribution. Built once in O(nonzeros) and shared (read-only, so thread-safe) by
/// every `MdpEnvironment` of every run.
///
/// Each nonzero of the model becomes one 32-byte, 32-byte-aligned slot holding the alias
/// threshold and both candidate outcomes (successor and reward), so one transition costs one
/// random number and touches a single cache line of the table.
///
/// **Start distribution**: the model's own when it has one (terminal states dropped and the
/// rest renormalised — `start_note()` says so), otherwise uniform over the non-terminal states.
class MdpSampler {
 public:
  /// Builds the tables of `m`, which must outlive the sampler. Throws `InvalidArgument` when
  /// `m` has no non-terminal state or its start distribution lies on terminal states only.
  explicit MdpSampler(const Mdp& m);
  /// Refused: the sampler keeps a pointer to the model, which a temporary would leave dangling.
  explicit MdpSampler(const Mdp&& m) = delete;

  /// The model.
  const Mdp& model() const noexcept { return *m_; }

  /// One sampled transition.
  struct Outcome {
    StateIndex next;  ///< successor state
    double reward;    ///< R(s, a, next)
    bool terminal;    ///< whether `next` is terminal
  };

  /// Samples a successor of row `k` with probability P(s'|s,a): one call of `rng()`, none when
  /// the row is deterministic.
  Outcome sample(RowIndex k, Rng& rng) const noexcept {
    const auto [first, n] = row_slots(k);
    const Slot* slot = &slots_[static_cast<std::size_t>(first)];
    int which = 0;
    if (n > 1) {
      const SplitDraw d = split_draw(rng(), n);
      slot += d.column;
      which = d.coin < slot->threshold ? 0 : 1;
    }
    const StateIndex code = slot->next[which];
    // Terminal successors are stored complemented (~s < 0), so the flag costs no memory.
    return {code < 0 ? ~code : code, slot->reward[which], code < 0};
  }

  /// Starts fetching the slot that `sample(k, rng)` will read, by peeking at `rng`'s next draw
  /// (`Rng::peek`; the generator is not advanced). Reads row `k`'s nonzero offsets, which
  /// `prefetch_row_offsets` can bring in beforehand.
  void prefetch(RowIndex k, const Rng& rng) const noexcept {
    const auto [first, n] = row_slots(k);
    std::size_t at = static_cast<std::size_t>(first);
    if (n > 1) at += split_draw(rng.peek(), n).column;
    prefetch_line(slots_.get() + at);
  }
  /// Starts fetching the nonzero offsets of state `s`'s rows (the first thing `prefetch` and
  /// `sample` read for a step from `s`). Reads `s`'s row offset, a small array that usually
  /// stays in cache.
  void prefetch_row_offsets(StateIndex s) const noexcept {
    if (m_->uniform_rows() && m_->uniform_row_nonzeros()) return;  // computed: nothing to fetch
    prefetch_line(m_->row_nonzeros().data() + m_->row_begin(s));
  }

  /// Row `a` of state `s` (`m.row_begin(s) + a`), computed without a load on a uniform model.
  RowIndex row(StateIndex s, int a) const noexcept {
    const RowIndex stride = m_->uniform_rows();
    return (stride ? s * stride : m_->row_begin(s)) + a;
  }

  /// Samples a start state (one call of `rng()`, none when the start is a single state).
  StateIndex sample_start(Rng& rng) const noexcept {
    if (start_states_.size() == 1) return start_states_[0];
    return start_states_[start_table_.sample(rng)];
  }

  /// The start distribution actually used (one probability per state; see the class notes).
  const std::vector<double>& start_distribution() const noexcept { return start_; }
  /// Empty, or a remark on how the start distribution was chosen (for the user's information).
  const std::string& start_note() const noexcept { return start_note_; }

  /// The model's state-row offsets as `ActionLayout` slot offsets (an MDP environment's actions
  /// in state s are its rows), shared by every environment and learner on this sampler.
  const std::shared_ptr<const std::vector<std::int64_t>>& action_offsets() const noexcept {
    return action_offsets_;
  }

  /// The probability the table of row `k` assigns to its `i`-th nonzero (for tests).
  double slot_probability(RowIndex k, NonzeroIndex i) const noexcept;

 private:
  struct alignas(32) Slot {
    std::uint64_t threshold;  // keep next[0] when the coin is below it
    StateIndex next[2];       // [0] this column's successor, [1] its alias's (~s if terminal)
    double reward[2];         // the matching rewards
  };
  // Row k's first slot and number of slots. On a uniform model (`Mdp::uniform_row_nonzeros`,
  // as `random` is) they are computed rather than loaded: one dependent load fewer on each
  // step's chain of misses.
  std::pair<NonzeroIndex, std::uint64_t> row_slots(RowIndex k) const noexcept {
    if (const NonzeroIndex n = m_->uniform_row_nonzeros())
      return {k * n, static_cast<std::uint64_t>(n)};
    const NonzeroIndex first = m_->nz_begin(k);
    return {first, static_cast<std::uint64_t>(m_->nz_end(k) - first)};
  }
  struct FreeSlots {
    void operator()(Slot* p) const noexcept;
  };
  const Mdp* m_;
  // Large tables are allocated on 2 MB boundaries and marked for transparent huge pages: a
  // step on a big model touches one random slot, and 4 KB pages would add a TLB miss to it.
  std::unique_ptr<Slot[], FreeSlots> slots_;
  std::shared_ptr<const std::vector<std::int64_t>> action_offsets_;
  std::vector<double> start_;
  std::vector<StateIndex> start_states_;
  AliasTable start_table_;
  std::string start_note_;
};

/// An `Mdp` as an environment: the hidden state is the observation, actions are the state's
/// rows in order, and each step samples the row's alias table in O(1).
///
/// An episode starts from the sampler's start distribution and ends when a terminal state is
/// reached (`terminated`) or after `max_episode_steps` steps (`truncated`; 0 = no limit).
/// `reset_to` is supported, for exploring starts.
class MdpEnvironment final : public Environment {
 public:
  /// An environment over a shared sampler (the usual way: build the sampler once per model).
  explicit MdpEnvironment(std::shared_ptr<const MdpSampler> sampler,
                          std::int64_t max_episode_steps = 0);
  /// An environment with its own sampler; `m` must outlive it and its clones.
  explicit MdpEnvironment(const Mdp& m, std::int64_t max_episode_steps = 0);
  /// Refused: the environment keeps a pointer to the model, which a temporary would leave
  /// dangling.
  explicit MdpEnvironment(const Mdp&& m, std::int64_t max_episode_steps = 0) = delete;

  StateIndex num_states() const noexcept override { return m_->num_states(); }
  std::span<const ActionIndex> actions(StateIndex s) const noexcept override {
    return m_->row_actions().subspan(static_cast<std::size_t>(m_->row_begin(s)),
                                     static_cast<std::size_t>(m_->num_actions_in(s)));
  }
  const std::vector<std::string>& state_names() const noexcept override {
    return m_->state_names();
  }
  const std::vector<std::string>& action_names() const noexcept override {
    return m_->action_names();
  }
  double discount() const noexcept override { return m_->discount(); }
  std::string name() const override { return m_->name(); }

  StateIndex reset(Rng& rng) override {
    t_ = 0;
    return s_ = sampler_->sample_start(rng);
  }
  StepResult step(int action, Rng& rng) override {
    const MdpSampler::Outcome o = sampler_->sample(sampler_->row(s_, action), rng);
    s_ = o.next;
    ++t_;
    return {.next = o.next,
            .terminated = o.terminal,
            .truncated = !o.terminal && limit_ > 0 && t_ >= limit_,
            .reward = o.reward};
  }
  StateIndex observation() const noexcept override { return s_; }
  /// The sampler's shared slot offsets (see `MdpSampler::action_offsets`).
  std::shared_ptr<const std::vector<std::int64_t>> action_offsets() const override {
    return sampler_->action_offsets();
  }
  /// Prefetches the alias slot the step will sample (see `MdpSampler::prefetch`).
  void prefetch_step(int action, const Rng& rng) const noexcept override {
    sampler_->prefetch(sampler_->row(s_, action), rng);
  }
  /// Prefetches the row offsets of `s` (see `MdpSampler::prefetch_row_offsets`).
  void prefetch_state(StateIndex s) const noexcept override {
    if (s >= 0 && s < m_->num_states()) sampler_->prefetch_row_offsets(s);
  }

  std::int64_t max_episode_steps() const noexcept override { return limit_; }
  void set_max_episode_steps(std::int64_t limit) override;

  bool supports_reset_to() const noexcept override { return true; }
  StateIndex reset_to(StateIndex s, Rng& rng) override;

  const Mdp* model() const noexcept override { return m_; }
  std::unique_ptr<Environment> clone() const override;

  /// The shared sampler.
  const std::shared_ptr<const MdpSampler>& sampler() const noexcept { return sampler_; }
  /// Steps taken in the current episode.
  std::int64_t episode_steps() const noexcept { return t_; }

 private:
  std::shared_ptr<const MdpSampler> sampler_;
  const Mdp* m_;
  std::int64_t limit_ = 0;
  StateIndex s_ = 0;
  std::int64_t t_ = 0;
};

}  // namespace mdp

#pragma once
/// @file
/// The discretiser adapter: any `VectorEnvironment` seen through a map from observation vectors
/// to cells becomes the tabular `Environment` that the tabular learners run on. The tabular
/// cart-pole and pendulum environments are exactly this adapter over their continuous tasks.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "mdp/env/environment.hpp"
#include "mdp/env/vector_environment.hpp"

namespace mdp {

/// A map from observation vectors onto cells `0 .. num_cells()-1` (the non-terminal
/// observations of the tabular view). Immutable once built, so clones share it.
class Discretiser {
 public:
  virtual ~Discretiser() = default;
  /// Number of cells.
  virtual StateIndex num_cells() const noexcept = 0;
  /// The cell of a (non-terminal) observation.
  virtual StateIndex cell_of(std::span<const double> observation) const noexcept = 0;
  /// One name per cell (Cassandra-safe: no spaces).
  virtual std::vector<std::string> cell_names() const = 0;
};

/// A uniform grid: dimension d is cut into `bins[d]` equal cells over [low[d], high[d]] and a
/// value outside is clipped into the edge cell. Cells are numbered row-major with dimension 0
/// outermost. The bin of v is ⌊(v − low)/(high − low)·bins⌋, clipped to [0, bins−1] (NaN goes
/// to bin 0).
class GridDiscretiser final : public Discretiser {
 public:
  /// A grid over the box [low, high] with `bins` cells per dimension; `names` (optional, one per
  /// dimension) prefix the per-dimension bin indices in the cell names (`x3_v5`). Throws
  /// `InvalidArgument` for mismatched sizes, a non-finite or empty range, bins < 1, or more
  /// than 10⁸ cells.
  GridDiscretiser(std::vector<double> low, std::vector<double> high, std::vector<int> bins,
                  std::vector<std::string> names = {});

  StateIndex num_cells() const noexcept override { return cells_; }
  StateIndex cell_of(std::span<const double> observation) const noexcept override;
  std::vector<std::string> cell_names() const override;

  /// Number of dimensions.
  int dimensions() const noexcept { return static_cast<int>(bins_.size()); }
  /// The bin of value `v` along dimension `d`.
  int bin(int d, double v) const noexcept;
  /// The per-dimension bin indices of `cell`.
  std::vector<int> bins_of(StateIndex cell) const;
  /// The centre of `cell` (a point inside it, for evaluating a cell's policy).
  std::vector<double> centre(StateIndex cell) const;
  /// Lower bounds of the grid.
  const std::vector<double>& low() const noexcept { return low_; }
  /// Upper bounds of the grid.
  const std::vector<double>& high() const noexcept { return high_; }
  /// Bins per dimension.
  const std::vector<int>& bins() const noexcept { return bins_; }

 private:
  std::vector<double> low_, high_;
  std::vector<int> bins_;
  std::vector<std::string> names_;
  StateIndex cells_ = 0;
};

/// A `VectorEnvironment` seen through a `Discretiser`: observation = the cell of the
/// continuous observation, or the terminal observation (index `num_cells()`, named
/// `terminal_name`) once the task has terminated. Rewards, termination, truncation, the step
/// limit and every random draw are the continuous task's, unchanged — the adapter only relabels
/// observations. A task that can terminate needs a terminal name; one that never terminates
/// (the swing-up) may pass an empty name, and then has no terminal observation.
class DiscretisedEnvironment : public Environment {
 public:
  /// The tabular view of `task` through `discretiser`.
  DiscretisedEnvironment(std::unique_ptr<VectorEnvironment> task,
                         std::shared_ptr<const Discretiser> discretiser,
                         std::string terminal_name = "END");
  /// A copy with its own clone of the continuous task (fresh state).
  DiscretisedEnvironment(const DiscretisedEnvironment& other);
  DiscretisedEnvironment& operator=(const DiscretisedEnvironment&) = delete;

  StateIndex num_states() const noexcept override { return shared_->num_states; }
  std::span<const ActionIndex> actions(StateIndex s) const noexcept override {
    if (shared_->has_terminal && s == shared_->num_states - 1) return {};
    return shared_->actions;
  }
  const std::vector<std::string>& state_names() const noexcept override {
    return shared_->state_names;
  }
  const std::vector<std::string>& action_names() const noexcept override {
    return task_->action_names();
  }
  double discount() const noexcept override { return task_->discount(); }
  std::string name() const override { return task_->name(); }

  StateIndex reset(Rng& rng) override;
  StepResult step(int action, Rng& rng) override;
  StateIndex observation() const noexcept override { return obs_; }

  std::int64_t max_episode_steps() const noexcept override { return task_->max_episode_steps(); }
  void set_max_episode_steps(std::int64_t limit) override { task_->set_max_episode_steps(limit); }

  std::unique_ptr<Environment> clone() const override;

  /// The terminal observation, or −1 when there is none.
  StateIndex terminal() const noexcept {
    return shared_->has_terminal ? shared_->num_states - 1 : -1;
  }
  /// The continuous task underneath (its hidden state, for evaluation and diagnostics).
  const VectorEnvironment& continuous() const noexcept { return *task_; }
  /// The discretiser.
  const Discretiser& discretiser() const noexcept { return *shared_->discretiser; }

 private:
  struct Shared {
    std::shared_ptr<const Discretiser> discretiser;
    std::vector<ActionIndex> actions;
    std::vector<std::string> state_names;
    StateIndex num_states = 0;
    bool has_terminal = false;
  };
  std::shared_ptr<const Shared> shared_;
  std::unique_ptr<VectorEnvironment> task_;
  StateIndex obs_ = 0;
};

}  // namespace mdp

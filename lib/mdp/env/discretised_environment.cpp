#include "mdp/env/discretised_environment.hpp"

#include <cmath>
#include <limits>

#include "mdp/model/error.hpp"

namespace mdp {

GridDiscretiser::GridDiscretiser(std::vector<double> low, std::vector<double> high,
                                 std::vector<int> bins, std::vector<std::string> names)
    : low_(std::move(low)),
      high_(std::move(high)),
      bins_(std::move(bins)),
      names_(std::move(names)) {
  if (low_.empty() || low_.size() != high_.size() || low_.size() != bins_.size())
    throw InvalidArgument("grid discretiser: low, high and bins must have the same, positive size");
  if (!names_.empty() && names_.size() != bins_.size())
    throw InvalidArgument("grid discretiser: give one name per dimension or none");
  long double cells = 1;
  for (std::size_t d = 0; d < bins_.size(); ++d) {
    if (!std::isfinite(low_[d]) || !std::isfinite(high_[d]) || !(high_[d] > low_[d]))
      throw InvalidArgument("grid discretiser: dimension " + std::to_string(d) +
                            " needs a finite range low < high");
    if (bins_[d] < 1)
      throw InvalidArgument("grid discretiser: dimension " + std::to_string(d) +
                            " needs at least one bin");
    cells *= bins_[d];
  }
  if (cells > 1e8) throw InvalidArgument("grid discretiser: more than 10^8 cells");
  cells_ = static_cast<StateIndex>(cells);
}

int GridDiscretiser::bin(int d, double v) const noexcept {
  const double f = std::floor((v - low_[d]) / (high_[d] - low_[d]) * bins_[d]);
  if (!(f >= 0.0)) return 0;
  if (f >= bins_[d] - 1) return bins_[d] - 1;
  return static_cast<int>(f);
}

StateIndex GridDiscretiser::cell_of(std::span<const double> x) const noexcept {
  StateIndex c = 0;
  for (int d = 0; d < dimensions(); ++d) c = c * bins_[d] + bin(d, x[d]);
  return c;
}

std::vector<int> GridDiscretiser::bins_of(StateIndex cell) const {
  std::vector<int> b(bins_.size());
  for (int d = dimensions() - 1; d >= 0; --d) {
    b[d] = static_cast<int>(cell % bins_[d]);
    cell /= bins_[d];
  }
  return b;
}

std::vector<double> GridDiscretiser::centre(StateIndex cell) const {
  const std::vector<int> b = bins_of(cell);
  std::vector<double> x(b.size());
  for (std::size_t d = 0; d < b.size(); ++d)
    x[d] = low_[d] + (high_[d] - low_[d]) * (b[d] + 0.5) / bins_[d];
  return x;
}

std::vector<std::string> GridDiscretiser::cell_names() const {
  std::vector<std::string> out;
  out.reserve(static_cast<std::size_t>(cells_));
  for (StateIndex c = 0; c < cells_; ++c) {
    const std::vector<int> b = bins_of(c);
    std::string s;
    for (std::size_t d = 0; d < b.size(); ++d) {
      if (d > 0) s += '_';
      s += names_.empty() ? "d" + std::to_string(d) : names_[d];
      s += std::to_string(b[d]);
    }
    out.push_back(std::move(s));
  }
  return out;
}

DiscretisedEnvironment::DiscretisedEnvironment(std::unique_ptr<VectorEnvironment> task,
                                               std::shared_ptr<const Discretiser> discretiser,
                                               std::string terminal_name)
    : task_(std::move(task)) {
  if (!task_ || !discretiser)
    throw InvalidArgument("discretised environment: needs a task and a discretiser");
  auto sh = std::make_shared<Shared>();
  sh->discretiser = std::move(discretiser);
  sh->actions.resize(static_cast<std::size_t>(task_->num_actions()));
  for (int a = 0; a < task_->num_actions(); ++a) sh->actions[a] = static_cast<ActionIndex>(a);
  sh->state_names = sh->discretiser->cell_names();
  sh->has_terminal = !terminal_name.empty();
  if (sh->has_terminal) sh->state_names.push_back(std::move(terminal_name));
  sh->num_states = static_cast<StateIndex>(sh->state_names.size());
  shared_ = std::move(sh);
}

DiscretisedEnvironment::DiscretisedEnvironment(const DiscretisedEnvironment& other)
    : Environment(other), shared_(other.shared_), task_(other.task_->clone()), obs_(other.obs_) {}

StateIndex DiscretisedEnvironment::reset(Rng& rng) {
  return obs_ = shared_->discretiser->cell_of(task_->reset(rng));
}

StepResult DiscretisedEnvironment::step(int action, Rng& rng) {
  const VectorStepResult v = task_->step(action, rng);
  if (v.terminated) {
    if (!shared_->has_terminal)
      throw Error(task_->name() + " terminated, but its tabular view has no terminal observation");
    obs_ = shared_->num_states - 1;
  } else {
    obs_ = shared_->discretiser->cell_of(task_->observation());
  }
  StepResult r;  // fields by name: the layout is StepResult's business
  r.next = obs_;
  r.reward = v.reward;
  r.terminated = v.terminated;
  r.truncated = v.truncated;
  return r;
}

std::unique_ptr<Environment> DiscretisedEnvironment::clone() const {
  return std::make_unique<DiscretisedEnvironment>(*this);
}

}  // namespace mdp

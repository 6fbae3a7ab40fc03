#include "mdp/problems/pendulum_environment.hpp"

#include "mdp/model/error.hpp"

namespace mdp::problems {

PendulumEnvironment::PendulumEnvironment(PendulumTask task) {
  task.validate();
  auto sh = std::make_shared<Shared>();
  sh->all_actions.resize(task.forces.size());
  for (std::size_t a = 0; a < task.forces.size(); ++a)
    sh->all_actions[a] = static_cast<ActionIndex>(a);
  sh->state_names = task.state_names();
  sh->action_names = task.action_names();
  limit_ = task.episode_steps;
  sh->task = std::move(task);
  shared_ = std::move(sh);
}

StateIndex PendulumEnvironment::reset(Rng& rng) {
  const PendulumTask& task = shared_->task;
  x_ = task.sample_start(rng);
  t_ = 0;
  return obs_ = task.cell_of(x_);
}

StepResult PendulumEnvironment::step(int action, Rng& rng) {
  const PendulumTask& task = shared_->task;
  x_ = task.simulator.step(x_, task.forces[static_cast<std::size_t>(action)], rng);
  ++t_;
  const bool fail = task.failed(x_);
  obs_ = fail ? task.fail_state() : task.cell_of(x_);
  // Fields by name: StepResult's layout is the environment layer's business.
  StepResult r;
  r.next = obs_;
  r.reward = task.reward(x_, obs_);
  r.terminated = fail;
  r.truncated = !fail && limit_ > 0 && t_ >= limit_;
  return r;
}

void PendulumEnvironment::set_max_episode_steps(std::int64_t limit) {
  if (limit < 0) throw InvalidArgument("the episode step limit must be non-negative");
  limit_ = limit;
}

std::unique_ptr<Environment> PendulumEnvironment::clone() const {
  auto e = std::make_unique<PendulumEnvironment>(*this);
  e->t_ = 0;
  return e;
}

}  // namespace mdp::problems

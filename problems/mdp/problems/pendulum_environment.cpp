#include "mdp/problems/pendulum_environment.hpp"

namespace mdp::problems {

namespace {

std::unique_ptr<VectorEnvironment> pendulum_task_for(const PendulumTask& task) {
  task.validate();
  return std::make_unique<PendulumVectorTask>(task);
}

}  // namespace

PendulumEnvironment::PendulumEnvironment(PendulumTask task)
    : DiscretisedEnvironment(pendulum_task_for(task), std::make_shared<PendulumDiscretiser>(task),
                             task.fail_state() >= 0 ? "FAIL" : "") {}

std::unique_ptr<Environment> PendulumEnvironment::clone() const {
  return std::make_unique<PendulumEnvironment>(*this);
}

}  // namespace mdp::problems

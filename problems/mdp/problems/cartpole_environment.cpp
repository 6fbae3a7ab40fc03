#include "mdp/problems/cartpole_environment.hpp"

#include "mdp/model/error.hpp"

namespace mdp::problems {

CartPoleEnvironment::CartPoleEnvironment(CartPoleDiscretisation d, double gamma,
                                         std::int64_t max_episode_steps) {
  d.validate();
  if (!(gamma > 0.0 && gamma <= 1.0))
    throw InvalidArgument("cartpole: the discount must be in (0, 1]");
  set_max_episode_steps(max_episode_steps);
  auto sh = std::make_shared<Shared>();
  sh->state_names = d.state_names();
  sh->disc = d;
  sh->gamma = gamma;
  sh->actions = {0, 1};
  sh->action_names = {"left", "right"};
  shared_ = std::move(sh);
}

std::string CartPoleEnvironment::name() const {
  return "cartpole (bins " + std::to_string(shared_->disc.bins) + ")";
}

StateIndex CartPoleEnvironment::reset(Rng& rng) {
  x_ = cartpole_reset(rng);
  t_ = 0;
  return obs_ = shared_->disc.cell_of(x_);
}

StepResult CartPoleEnvironment::step(int action, Rng& /*rng*/) {
  const CartPoleDiscretisation& d = shared_->disc;
  x_ = cartpole_step(d.plant, x_, action);
  ++t_;
  const bool done = cartpole_terminated(d.plant, x_);
  obs_ = done ? d.terminal() : d.cell_of(x_);
  StepResult r;  // fields by name: the layout is the environment layer's business
  r.next = obs_;
  r.reward = 1.0;
  r.terminated = done;
  r.truncated = !done && limit_ > 0 && t_ >= limit_;
  return r;
}

void CartPoleEnvironment::set_max_episode_steps(std::int64_t limit) {
  if (limit < 0) throw InvalidArgument("the episode step limit must be non-negative");
  limit_ = limit;
}

std::unique_ptr<Environment> CartPoleEnvironment::clone() const {
  auto e = std::make_unique<CartPoleEnvironment>(*this);
  e->t_ = 0;
  return e;
}

}  // namespace mdp::problems

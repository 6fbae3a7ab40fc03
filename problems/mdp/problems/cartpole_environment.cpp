#include "mdp/problems/cartpole_environment.hpp"

#include "mdp/model/error.hpp"

namespace mdp::problems {

std::shared_ptr<const GridDiscretiser> cartpole_grid(const CartPoleDiscretisation& d) {
  d.validate();
  const CartPolePlant& p = d.plant;
  return std::make_shared<const GridDiscretiser>(
      std::vector<double>{-p.x_threshold, -d.x_dot_limit, -p.theta_threshold, -d.theta_dot_limit},
      std::vector<double>{p.x_threshold, d.x_dot_limit, p.theta_threshold, d.theta_dot_limit},
      std::vector<int>(4, d.bins), std::vector<std::string>{"x", "v", "t", "w"});
}

namespace {

std::unique_ptr<VectorEnvironment> cartpole_task_for(const CartPoleDiscretisation& d, double gamma,
                                                     std::int64_t limit) {
  d.validate();
  return std::make_unique<CartPoleTask>(d.plant, gamma, limit);
}

}  // namespace

CartPoleEnvironment::CartPoleEnvironment(CartPoleDiscretisation d, double gamma,
                                         std::int64_t max_episode_steps)
    : DiscretisedEnvironment(cartpole_task_for(d, gamma, max_episode_steps), cartpole_grid(d),
                             "END"),
      disc_(d) {}

std::string CartPoleEnvironment::name() const {
  return "cartpole (bins " + std::to_string(disc_.bins) + ")";
}

std::unique_ptr<Environment> CartPoleEnvironment::clone() const {
  return std::make_unique<CartPoleEnvironment>(*this);
}

}  // namespace mdp::problems

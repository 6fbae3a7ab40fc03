#pragma once
/// @file
/// The tabular cart-pole as an `Environment` for the learners (see problems/cartpole.hpp): the
/// continuous `CartPoleTask` seen through a grid discretiser.

#include <memory>

#include "mdp/env/discretised_environment.hpp"
#include "mdp/problems/cartpole.hpp"
#include "mdp/problems/cartpole_task.hpp"

namespace mdp::problems {

/// The grid of a `CartPoleDiscretisation` as a `GridDiscretiser`: `bins` cells per variable
/// over x ∈ [−2.4, 2.4], ẋ ∈ [−v, v], θ ∈ [−12°, 12°], θ̇ ∈ [−w, w] (edge cells absorb what lies
/// beyond), x outermost, cells named `x{i}_v{j}_t{k}_w{l}` — the cells of
/// `CartPoleDiscretisation::cell_of`, computed by the same formula.
std::shared_ptr<const GridDiscretiser> cartpole_grid(const CartPoleDiscretisation& d);

/// Gymnasium's CartPole seen through `CartPoleDiscretisation`: observation = the cell of the
/// hidden continuous state, actions `left` (−10 N) and `right` (+10 N), reward +1 every step
/// including the one that terminates (Gymnasium's convention), the terminal observation `END`
/// once |x| > 2.4 or |θ| > 12°. Episodes are truncated after `max_episode_steps()` steps
/// (200, CartPole-v0's limit, by default). It is exactly `DiscretisedEnvironment` over
/// `CartPoleTask` with `cartpole_grid`.
class CartPoleEnvironment final : public DiscretisedEnvironment {
 public:
  /// An environment with discretisation `d` (validated), discount `gamma` ∈ (0, 1] and an
  /// episode step limit.
  explicit CartPoleEnvironment(CartPoleDiscretisation d = {}, double gamma = 0.99,
                               std::int64_t max_episode_steps = 200);

  std::string name() const override;
  std::unique_ptr<Environment> clone() const override;

  /// The discretisation.
  const CartPoleDiscretisation& discretisation() const noexcept { return disc_; }
  /// The hidden continuous state.
  const CartPoleState& continuous_state() const noexcept {
    return static_cast<const CartPoleTask&>(continuous()).state();
  }

 private:
  CartPoleDiscretisation disc_;
};

}  // namespace mdp::problems

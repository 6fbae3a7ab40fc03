#include "mdp/problems/all.hpp"

#include "mdp/problems/blackjack.hpp"
#include "mdp/problems/car_rental.hpp"
#include "mdp/problems/cliff_walk.hpp"
#include "mdp/problems/forest.hpp"
#include "mdp/problems/gamblers.hpp"
#include "mdp/problems/gridworld.hpp"
#include "mdp/problems/max_bias.hpp"
#include "mdp/problems/pendulum_model.hpp"
#include "mdp/problems/random_mdp.hpp"
#include "mdp/problems/random_walk.hpp"
#include "mdp/problems/recycling_robot.hpp"
#include "mdp/problems/tank_duel.hpp"
#include "mdp/problems/tic_tac_toe.hpp"
#include "mdp/problems/windy_gridworld.hpp"

namespace mdp::problems {

void register_all_problems() {
  register_recycling_robot();
  register_gridworld();
  register_cliff_walk();
  register_windy_gridworld();
  register_random_walk();
  register_forest();
  register_gamblers();
  register_car_rental();
  register_blackjack();
  register_max_bias();
  register_random_mdp();
  register_pendulum();
  register_tic_tac_toe();
  register_tank_duel();
}

}  // namespace mdp::problems

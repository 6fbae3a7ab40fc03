#include "problems/all.hpp"

#include "problems/blackjack.hpp"
#include "problems/car_rental.hpp"
#include "problems/cliff_walk.hpp"
#include "problems/forest.hpp"
#include "problems/gamblers.hpp"
#include "problems/gridworld.hpp"
#include "problems/max_bias.hpp"
#include "problems/pendulum_model.hpp"
#include "problems/random_mdp.hpp"
#include "problems/random_walk.hpp"
#include "problems/recycling_robot.hpp"
#include "problems/windy_gridworld.hpp"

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
}

}  // namespace mdp::problems

#include "mdp/problems/continuous.hpp"

#include <algorithm>

#include "mdp/model/error.hpp"
#include "mdp/problems/cartpole_task.hpp"
#include "mdp/problems/mountain_car.hpp"
#include "mdp/problems/pendulum_vector_task.hpp"

namespace mdp::problems {

namespace {

std::string trim_spec(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

ParameterSpec cont_gamma_spec(const char* def) {
  ParameterSpec p = real_parameter("gamma", def, "discount", 0.0, 1.0);
  auto inner = p.check;
  p.check = [inner](std::string_view v) -> std::optional<std::string> {
    if (inner) {
      if (auto why = inner(v)) return why;
    }
    if (std::stod(std::string(v)) <= 0.0) return std::string("must be in (0, 1]");
    return std::nullopt;
  };
  return p;
}

ParameterSpec cont_steps_spec(const char* def, const char* what) {
  return integer_parameter("max_steps", def, what, 0);
}

std::vector<ContinuousProblemInfo> cont_build_list() {
  std::vector<ContinuousProblemInfo> v;
  v.push_back({"cartpole",
               "Gymnasium CartPole-v1: balance a pole on a cart (Barto, Sutton & Anderson 1983); "
               "+1 a step, Euler, 4 continuous variables",
               {cont_gamma_spec("0.99"),
                cont_steps_spec("500", "episode step limit (truncation; 0 = none; v1: 500)")},
               [](const ParameterSet& p) -> std::unique_ptr<VectorEnvironment> {
                 return std::make_unique<CartPoleTask>(CartPolePlant{}, p.real("gamma"),
                                                       p.integer("max_steps"));
               }});
  v.push_back({"mountain-car",
               "Mountain car (Sutton & Barto Example 10.1): rock an underpowered car up a hill; "
               "-1 a step, (x, v) continuous, 3 throttles",
               {cont_gamma_spec("1"),
                cont_steps_spec("10000",
                                "episode step limit (truncation; 0 = none; the book has none, the "
                                "default only guards against a policy that never arrives)")},
               [](const ParameterSet& p) -> std::unique_ptr<VectorEnvironment> {
                 return std::make_unique<MountainCarTask>(p.real("gamma"), p.integer("max_steps"));
               }});
  auto pendulum_params = [](const PendulumTask& t, bool balance) {
    std::vector<ParameterSpec> ps{
        cont_gamma_spec("0.99"),
        integer_parameter("max_steps", std::to_string(t.episode_steps),
                          "steps per episode (of 0.1 s)", 1),
        real_parameter("noise", "10", "half-width of the uniform actuator noise (N)", 0.0, 1e6)};
    if (balance)
      ps.push_back(choice_parameter("reward", "quad",
                                    "quad: -(theta/(pi/2))^2 a step, -1/(1-gamma) on failure; "
                                    "lspi: -1 on failure only; goal: -1 a step off centre",
                                    {"quad", "lspi", "goal"}));
    return ps;
  };
  auto pendulum_make = [](PendulumTask t, const ParameterSet& p) {
    t.gamma = p.real("gamma");
    t.episode_steps = static_cast<int>(p.integer("max_steps"));
    t.simulator.noise = p.real("noise");
    if (t.kind == PendulumTaskKind::balance)
      t.balance_reward = parse_balance_reward(p.text("reward"));
    return std::make_unique<PendulumVectorTask>(std::move(t));
  };
  v.push_back({"pendulum-balance",
               "Inverted pendulum on a cart (Wang, Tanaka & Griffin 1996; Lagoudakis & Parr "
               "2003): keep it upright from near the top; (theta, omega) continuous, 5 forces",
               pendulum_params(PendulumTask::balance(), true),
               [pendulum_make](const ParameterSet& p) -> std::unique_ptr<VectorEnvironment> {
                 return pendulum_make(PendulumTask::balance(), p);
               }});
  v.push_back({"pendulum-swingup",
               "Inverted pendulum swing-up: from hanging, reward -|theta| a step; "
               "(theta, omega) continuous, 5 forces",
               pendulum_params(PendulumTask::swingup(), false),
               [pendulum_make](const ParameterSet& p) -> std::unique_ptr<VectorEnvironment> {
                 return pendulum_make(PendulumTask::swingup(), p);
               }});
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return v;
}

}  // namespace

const std::vector<ContinuousProblemInfo>& continuous_problems() {
  static const std::vector<ContinuousProblemInfo> list = cont_build_list();
  return list;
}

bool is_continuous_problem(std::string_view name) {
  const std::string n = trim_spec(name.substr(0, name.find(':')));
  for (const auto& p : continuous_problems())
    if (p.name == n) return true;
  return false;
}

const ContinuousProblemInfo& continuous_problem_info(std::string_view name) {
  for (const auto& p : continuous_problems())
    if (p.name == name) return p;
  std::string names;
  for (const auto& p : continuous_problems()) names += (names.empty() ? "" : ", ") + p.name;
  throw InvalidArgument("unknown continuous task '" + std::string(name) +
                        "' (continuous tasks: " + names + ")");
}

std::unique_ptr<VectorEnvironment> make_vector_environment(std::string_view spec) {
  const auto colon = spec.find(':');
  const std::string name = trim_spec(spec.substr(0, colon));
  const ContinuousProblemInfo& info = continuous_problem_info(name);
  const std::string owner = "continuous task '" + info.name + "'";
  ParameterValues values;
  if (colon != std::string_view::npos) values = parse_parameter_list(owner, spec.substr(colon + 1));
  const ParameterSet set(owner, info.parameters, std::move(values));
  return info.make(set);
}

}  // namespace mdp::problems

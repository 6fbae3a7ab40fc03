#include "mdp/learn/mlp_q.hpp"

namespace mdp {

const std::vector<ParameterSpec>& mlp_q_parameters() {
  static const std::vector<ParameterSpec> specs = [] {
    std::vector<ParameterSpec> p;
    for (const ParameterSpec& s : dqn_parameters())
      if (s.name == "network" || s.name == "activation" || s.name == "gamma" ||
          s.name == "max_grad_norm")
        p.push_back(s);
    p.push_back(real_parameter("learning_rate", "0.001", "optimiser step size", 1e-12, 10.0));
    p.push_back(choice_parameter("optimizer", "sgd", "optimiser", {"sgd", "adam", "rprop"}));
    p.push_back(choice_parameter("loss", "mse", "regression loss", {"mse", "huber"}));
    p.push_back(real_parameter("epsilon_start", "1", "ε at the first step", 0.0, 1.0));
    p.push_back(real_parameter("epsilon_end", "0.05", "ε after the decay", 0.0, 1.0));
    p.push_back(integer_parameter("epsilon_decay_steps", "10000",
                                  "steps of the linear ε decay (0: ε_end throughout)", 0));
    return p;
  }();
  return specs;
}

DqnSettings mlp_q_settings(const ParameterSet& q) {
  DqnSettings s;
  s.hidden = parse_layer_sizes(q.text("network"));
  s.activation = parse_activation(q.text("activation"));
  s.gamma = q.real("gamma");
  s.max_grad_norm = q.real("max_grad_norm");
  s.optimizer.kind = parse_optimizer(q.text("optimizer"));
  s.optimizer.learning_rate = q.real("learning_rate");
  s.loss = parse_loss(q.text("loss"));
  s.epsilon_start = q.real("epsilon_start");
  s.epsilon_end = q.real("epsilon_end");
  s.epsilon_decay_steps = q.integer("epsilon_decay_steps");
  // Online: learn from each transition once, as it happens, towards a target computed with
  // the current weights (the target network is the online one, copied after every update).
  s.buffer_size = 1;
  s.learning_starts = 1;
  s.train_frequency = 1;
  s.gradient_steps = 1;
  s.batch_size = 1;
  s.draw_size = 0;
  s.target_update = 1;
  s.target_unit = TargetUpdateUnit::steps;
  s.tau = 1.0;
  return s;
}

VectorAlgorithmInfo mlp_q_algorithm() {
  VectorAlgorithmInfo info;
  info.name = "mlp-q";
  info.title = "Online Q-learning with an MLP";
  info.source = "lecture notes (generalisation, first approach); S&B §10.1 eq. 10.2";
  info.parameters = mlp_q_parameters();
  info.make = [](const VectorEnvironment& env, const ParameterSet& settings, Rng& init) {
    return std::unique_ptr<VectorLearner>(
        std::make_unique<Dqn>(env, mlp_q_settings(settings), init, "mlp-q"));
  };
  return info;
}

}  // namespace mdp

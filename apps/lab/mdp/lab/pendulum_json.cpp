#include "mdp/lab/pendulum_json.hpp"

#include <cmath>
#include <cstdint>

namespace mdp::lab {

namespace {

nlohmann::json finite_or_null(double x) {
  return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr);
}

nlohmann::json flight_json(const mdp::problems::FlightResult& f, bool balance) {
  nlohmann::json j{{"flights", f.flights},
                   {"seconds_per_flight", f.steps * f.seconds_per_step},
                   {"mean_reward_per_step", f.mean_reward_per_step}};
  if (balance) {
    j["success_rate"] = f.success_rate;
    j["successes"] = f.successes;
    j["mean_abs_theta_last_10s"] = f.mean_abs_theta_last_10s;
  } else {
    j["median_time_to_upright"] = finite_or_null(f.median_time_to_upright);
    j["reached_upright"] = f.reached_upright;
    j["fraction_up_last_10s"] = f.fraction_up_last_10s;
    nlohmann::json t = nlohmann::json::array();
    for (double x : f.time_to_upright) t.push_back(finite_or_null(x));
    j["time_to_upright"] = t;
  }
  return j;
}

// A count that may be a median of an even number of counts (x.5), or NaN for "none".
nlohmann::json count_json(double x) {
  if (!std::isfinite(x)) return nullptr;
  if (x == std::floor(x)) return static_cast<std::int64_t>(x);
  return x;
}

nlohmann::json learner_json(const mdp::lab::QLambdaResult& q, bool balance) {
  auto opt = [](std::int64_t x) { return x >= 0 ? nlohmann::json(x) : nlohmann::json(nullptr); };
  nlohmann::json qj;
  qj["episodes"] = q.episodes;
  qj["transitions_sampled"] = q.transitions;
  qj["evaluation_transitions"] = q.evaluation_transitions;
  qj["reached_target"] = q.reached;
  qj["episodes_to_target"] = opt(q.episodes_to_target);
  qj["transitions_to_target"] = opt(q.transitions_to_target);
  if (!balance) {
    qj["episodes_to_upright"] = opt(q.episodes_to_upright);
    qj["transitions_to_upright"] = opt(q.transitions_to_upright);
  }
  qj["seconds"] = q.seconds;
  qj["flight"] = flight_json(q.flight, balance);
  nlohmann::json curve = nlohmann::json::array();
  for (const auto& c : q.curve)
    curve.push_back({{"episodes", c.episodes},
                     {"transitions", c.transitions},
                     {"success", c.success},
                     {"median_time_to_upright", finite_or_null(c.median_time_to_upright)},
                     {"mean_reward_per_step", c.mean_reward_per_step}});
  qj["curve"] = curve;
  qj["partial"] = q.partial;
  return qj;
}

}  // namespace

nlohmann::json pendulum_result_json(const mdp::lab::PendulumStudyResult& r) {
  const bool balance = r.task.kind == problems::PendulumTaskKind::balance;
  const auto& mb = r.model;
  nlohmann::json j;
  j["task"] = r.task.name();
  j["model_source"] = to_string(r.source);
  j["design"] = mb.design;
  j["seed"] = r.seed;
  j["partial"] = r.partial;
  j["states"] = mb.states;
  j["actions"] = mb.actions;
  j["rows"] = mb.rows;
  j["nonzeros"] = mb.nonzeros;
  j["unvisited_rows"] = mb.unvisited_rows;
  j["transitions_sampled"] = mb.transitions_sampled;
  j["model_transitions"] = mb.model_transitions;
  j["sample_seconds"] = mb.sample_seconds;
  j["method"] = mb.solution.method;
  j["iterations"] = mb.solution.iterations;
  j["solve_seconds"] = mb.solution.seconds;
  j["error_bound"] = mb.solution.error_bound;
  j["discount"] = r.task.gamma;
  j["flight"] = flight_json(mb.flight, balance);
  if (balance)
    j["success_rate"] = mb.flight.success_rate;
  else
    j["median_time_to_upright"] = finite_or_null(mb.flight.median_time_to_upright);
  if (mb.fit) {
    const auto& f = *mb.fit;
    const auto& t = mb.true_plant;
    j["fit"] = {
        {"m", f.plant.m},
        {"M", f.plant.M},
        {"l", f.plant.l},
        {"relative_error",
         {{"m", std::abs(f.plant.m - t.m) / t.m},
          {"M", std::abs(f.plant.M - t.M) / t.M},
          {"l", std::abs(f.plant.l - t.l) / t.l}}},
        {"standard_error",
         {{"m", f.fit.standard_errors[0]},
          {"M", f.fit.standard_errors[1]},
          {"l", f.fit.standard_errors[2]}}},
        {"true", {{"m", t.m}, {"M", t.M}, {"l", t.l}}},
        // What the data determine best: l (g/l), m + M (the force gain) and the mass
        // ratio m/(m+M) (see problems/pendulum_sysid.hpp).
        {"combinations",
         {{"total_mass", f.plant.m + f.plant.M},
          {"mass_ratio", f.plant.m / (f.plant.m + f.plant.M)},
          {"relative_error",
           {{"total_mass", std::abs(f.plant.m + f.plant.M - (t.m + t.M)) / (t.m + t.M)},
            {"mass_ratio", std::abs(f.plant.m / (f.plant.m + f.plant.M) - t.m / (t.m + t.M)) /
                               (t.m / (t.m + t.M))}}}}},
        {"transitions", f.transitions},
        {"seconds_of_data", f.seconds_of_data},
        {"algorithm", f.fit.algorithm},
        {"evaluations", f.fit.evaluations},
        {"status", f.fit.status}};
  }
  if (!r.q_lambda.empty()) {
    // The fields are medians over the learners (with one learner, that learner's numbers);
    // "per_learner" has each learner in full.
    const auto q = mdp::lab::summarize(r.q_lambda);
    nlohmann::json qj;
    qj["states"] = mb.states;
    qj["actions"] = mb.actions;
    // A model-free learner has no model to solve: the model's fields are null.
    qj["nonzeros"] = nullptr;
    qj["solve_seconds"] = nullptr;
    qj["learners"] = q.learners;
    qj["reached_learners"] = q.reached;
    qj["reached_target"] = q.reached == q.learners;
    qj["episodes"] = count_json(q.episodes);
    // The training transitions: until the bar where it was reached (training stops there).
    qj["transitions_sampled"] = count_json(q.transitions);
    qj["evaluation_transitions"] = q.evaluation_transitions;
    qj["episodes_to_target"] = count_json(q.episodes_to_target);
    qj["transitions_to_target"] = count_json(q.transitions_to_target);
    qj["episodes_to_target_range"] =
        q.reached ? nlohmann::json::array({q.min_episodes_to_target, q.max_episodes_to_target})
                  : nlohmann::json(nullptr);
    if (balance) {
      qj["success_rate"] = finite_or_null(q.success_rate);
      qj["mean_abs_theta_last_10s"] = finite_or_null(q.mean_abs_theta_last_10s);
    } else {
      qj["median_time_to_upright"] = finite_or_null(q.median_time_to_upright);
      qj["reached_upright_learners"] = q.reached_upright;
      qj["episodes_to_upright"] = count_json(q.episodes_to_upright);
      qj["transitions_to_upright"] = count_json(q.transitions_to_upright);
    }
    qj["mean_reward_per_step"] = finite_or_null(q.mean_reward_per_step);
    qj["partial"] = q.partial;
    nlohmann::json per = nlohmann::json::array();
    for (const auto& l : r.q_lambda) per.push_back(learner_json(l, balance));
    qj["per_learner"] = per;
    j["q_lambda"] = qj;
  }
  return j;
}

}  // namespace mdp::lab

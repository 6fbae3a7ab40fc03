#include "mdp/lab/pendulum_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "mdp/lab/format.hpp"
#include "mdp/lab/json_number.hpp"

namespace mdp::lab {

using problems::PendulumTask;
using problems::PendulumTaskKind;

namespace {

std::string seconds_text(double s) {
  return std::isfinite(s) ? fmt::format("{:.2f} s", s) : "never";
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

nlohmann::json learner_json(const QLambdaResult& q, bool balance) {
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

nlohmann::json pendulum_result_json(const PendulumStudyResult& r) {
  const bool balance = r.task.kind == PendulumTaskKind::balance;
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
  j["method"] = mdp::to_string(mb.solution.method);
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
    const auto q = summarize(r.q_lambda);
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

std::string pendulum_result_text(const PendulumStudyResult& r, const PendulumStudyOptions& o) {
  std::ostringstream out;
  const bool balance = r.task.kind == PendulumTaskKind::balance;
  const auto& mb = r.model;
  const auto& sim = r.task.simulator;
  std::string forces;
  for (double f : r.task.forces) forces += (forces.empty() ? "" : "/") + num(f);
  out << fmt::format(
      "{}: the cart-pendulum of Wang, Tanaka & Griffin (1996) as in Lagoudakis & Parr\n"
      "  plant m {} kg, M {} kg, l {} m, g {}; forces {} N + U(-{}, {}) N noise; "
      "dt {} s, RK4 x {}\n\n",
      r.task.name(), num(sim.plant.m), num(sim.plant.M), num(sim.plant.l), num(sim.plant.g), forces,
      num(sim.noise), num(sim.noise), num(sim.dt), sim.substeps);
  if (mb.fit) {
    const auto& f = *mb.fit;
    const auto& t = mb.true_plant;
    out << fmt::format(
        "identify {} s of noisy data ({} transitions; sensor noise {} rad, {} rad/s), {} in {} "
        "evaluations:\n",
        num(f.seconds_of_data), f.transitions, num(o.recording.sigma_theta),
        num(o.recording.sigma_omega), f.fit.algorithm, f.fit.evaluations);
    std::vector<std::vector<std::string>> rows{
        {"parameter", "true", "fitted", "rel. error", "std. error"}};
    const double fitted[] = {f.plant.m, f.plant.M, f.plant.l};
    const double truth[] = {t.m, t.M, t.l};
    const char* names[] = {"m (kg)", "M (kg)", "l (m)"};
    for (int i = 0; i < 3; ++i)
      rows.push_back({names[i], num(truth[i]), num(fitted[i], 5),
                      fmt::format("{:.2f}%", 100.0 * std::abs(fitted[i] - truth[i]) / truth[i]),
                      num(f.fit.standard_errors[static_cast<std::size_t>(i)], 3)});
    const double tot = f.plant.m + f.plant.M, ttot = t.m + t.M;
    out << table(rows)
        << fmt::format(
               "identifiable combinations: l {} ({:.2f}%), m + M {} ({:.2f}%), "
               "m/(m+M) {} ({:.2f}%)\n\n",
               num(f.plant.l, 4), 100.0 * std::abs(f.plant.l - t.l) / t.l, num(tot, 4),
               100.0 * std::abs(tot - ttot) / ttot, num(f.plant.m / tot, 4),
               100.0 * std::abs(f.plant.m / tot - t.m / ttot) / (t.m / ttot));
  }
  if (r.partial && mb.rows == 0) {
    out << "PARTIAL: interrupted while learning the model\n";
    return out.str();
  }
  out << fmt::format(
      "model    {}\n         {} states, {} actions, {} rows, {} nonzeros ({:.2f} per row), "
      "{} unvisited rows\n         {} true-simulator transitions{} in {:.2f} s\n",
      mb.design, mb.states, mb.actions, mb.rows, mb.nonzeros,
      static_cast<double>(mb.nonzeros) / static_cast<double>(std::max<mdp::RowIndex>(1, mb.rows)),
      mb.unvisited_rows, thousands(mb.transitions_sampled),
      mb.model_transitions
          ? " (+ " + thousands(mb.model_transitions) + " from the fitted simulator)"
          : "",
      mb.sample_seconds);
  if (mb.solution.value.empty()) {
    out << "PARTIAL: interrupted while solving\n";
    return out.str();
  }
  out << fmt::format(
      "solve    {}: {} iterations in {:.3f} s, every value within {} of the model's optimum "
      "(gamma {})\n",
      mdp::to_string(mb.solution.method), mb.solution.iterations, mb.solution.seconds,
      num(mb.solution.error_bound, 2), num(r.task.gamma));
  const auto& f = mb.flight;
  if (f.flights == 0) {
    out << "PARTIAL: interrupted while flying the policy\n";
    return out.str();
  }
  const double flight_seconds = f.steps * f.seconds_per_step;
  if (balance)
    out << fmt::format(
        "fly      {} starts with theta, omega ~ U(-{}, {}), {} s each on the true noisy plant: "
        "{}/{} stayed up ({}); mean |theta| over the last 10 s {:.3f} rad\n",
        f.flights, num(r.task.start_half_width), num(r.task.start_half_width), num(flight_seconds),
        f.successes, f.flights, pct(f.success_rate), f.mean_abs_theta_last_10s);
  else
    out << fmt::format(
        "fly      {} flights from hanging (theta = pi), {} s each on the true noisy plant: "
        "{}/{} reached upright (|theta| < {}); median time to upright {}; {} of the last 10 s "
        "within 30 deg\n",
        f.flights, num(flight_seconds), f.reached_upright, f.flights, num(r.task.upright_angle),
        seconds_text(f.median_time_to_upright), pct(f.fraction_up_last_10s));

  if (!r.q_lambda.empty()) {
    double seconds = 0.0;
    for (const auto& q : r.q_lambda) seconds += q.seconds;
    out << fmt::format(
        "\nQ(lambda) Watkins, lambda {}, alpha {}, epsilon {}, Q0 0, on the simulator: {} "
        "learner{}, {:.1f} s{}\n",
        num(o.q_lambda.lambda), num(o.q_lambda.alpha), num(o.q_lambda.epsilon), r.q_lambda.size(),
        r.q_lambda.size() == 1 ? "" : "s", seconds,
        r.q_lambda.back().partial ? " (PARTIAL: interrupted)" : "");
  }
  out << '\n';
  std::vector<std::vector<std::string>> rows;
  if (balance) {
    rows.push_back({"approach", "simulator transitions", "episodes", "states", "nonzeros",
                    "solve s", "iterations", fmt::format("up {} s", num(flight_seconds)),
                    "mean |theta|"});
    rows.push_back({"learned model + " + mdp::to_string(mb.solution.method),
                    thousands(mb.transitions_sampled), "0", std::to_string(mb.states),
                    std::to_string(mb.nonzeros), fmt::format("{:.3f}", mb.solution.seconds),
                    std::to_string(mb.solution.iterations), pct(f.success_rate),
                    fmt::format("{:.3f}", f.mean_abs_theta_last_10s)});
    // Training stops when the bar is reached, so a learner's numbers are those at the target.
    const std::size_t L = r.q_lambda.size();
    for (std::size_t i = 0; i < L; ++i) {
      const auto& q = r.q_lambda[i];
      const std::string who = L > 1 ? fmt::format("Q(lambda) #{}", i + 1) : "Q(lambda)";
      rows.push_back(
          {fmt::format("{}, {} {}", who, pct(o.q_lambda.target_success),
                       q.reached ? "reached" : "not reached"),
           thousands(q.transitions), std::to_string(q.episodes), std::to_string(mb.states), "-",
           "-", "-", q.flight.flights ? pct(q.flight.success_rate) : "-",
           q.flight.flights ? fmt::format("{:.3f}", q.flight.mean_abs_theta_last_10s) : "-"});
    }
    if (L > 1) {
      const auto q = summarize(r.q_lambda);
      rows.push_back({fmt::format("Q(lambda), median of {}", L),
                      thousands(std::lround(q.transitions)), num(q.episodes),
                      std::to_string(mb.states), "-", "-", "-",
                      std::isfinite(q.success_rate) ? pct(q.success_rate) : "-",
                      std::isfinite(q.mean_abs_theta_last_10s)
                          ? fmt::format("{:.3f}", q.mean_abs_theta_last_10s)
                          : "-"});
    }
  } else {
    rows.push_back({"approach", "simulator transitions", "episodes", "states", "nonzeros",
                    "solve s", "iterations", "reached upright", "median time to upright",
                    "reward per step"});
    rows.push_back(
        {"learned model + " + mdp::to_string(mb.solution.method), thousands(mb.transitions_sampled),
         "0", std::to_string(mb.states), std::to_string(mb.nonzeros),
         fmt::format("{:.3f}", mb.solution.seconds), std::to_string(mb.solution.iterations),
         fmt::format("{}/{}", f.reached_upright, f.flights), seconds_text(f.median_time_to_upright),
         fmt::format("{:.3f}", f.mean_reward_per_step)});
    const std::size_t L = r.q_lambda.size();
    for (std::size_t i = 0; i < L; ++i) {
      const auto& q = r.q_lambda[i];
      const std::string who = L > 1 ? fmt::format("Q(lambda) #{}", i + 1) : "Q(lambda)";
      rows.push_back(
          {who + " first upright in all",
           q.episodes_to_upright >= 0 ? thousands(q.transitions_to_upright) : "not reached",
           q.episodes_to_upright >= 0 ? std::to_string(q.episodes_to_upright) : "-",
           std::to_string(mb.states), "-", "-", "-", "-", "-", "-"});
      rows.push_back({who + " to the model's median",
                      q.reached ? thousands(q.transitions_to_target) : "not reached",
                      q.reached ? std::to_string(q.episodes_to_target) : "-",
                      std::to_string(mb.states), "-", "-", "-", "-", "-", "-"});
      const bool flown = q.flight.flights > 0;
      rows.push_back(
          {who + " at the end", thousands(q.transitions), std::to_string(q.episodes),
           std::to_string(mb.states), "-", "-", "-",
           flown ? fmt::format("{}/{}", q.flight.reached_upright, q.flight.flights) : "-",
           flown ? seconds_text(q.flight.median_time_to_upright) : "-",
           flown ? fmt::format("{:.3f}", q.flight.mean_reward_per_step) : "-"});
    }
    if (L > 1) {
      const auto q = summarize(r.q_lambda);
      rows.push_back(
          {fmt::format("Q(lambda), median of {} at the end", L),
           thousands(std::lround(q.transitions)), num(q.episodes), std::to_string(mb.states), "-",
           "-", "-", "-", seconds_text(q.median_time_to_upright),
           std::isfinite(q.mean_reward_per_step) ? fmt::format("{:.3f}", q.mean_reward_per_step)
                                                 : "-"});
    }
  }
  out << table(rows);
  if (r.partial) out << "\nPARTIAL: interrupted; the numbers above cover what finished\n";
  return out.str();
}

}  // namespace mdp::lab

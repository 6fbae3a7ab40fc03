#include "mdp/lab/cartpole_report.hpp"

#include <fmt/format.h>

#include <sstream>

#include "mdp/lab/format.hpp"

namespace mdp::lab {

nlohmann::json cartpole_result_json(const CartPoleExperimentResult& r) {
  const auto& o = r.options;
  nlohmann::json j;
  j["experiment"] = "cartpole";
  j["bins"] = o.discretisation.bins;
  j["states"] = o.discretisation.num_states();
  j["runs"] = o.runs;
  j["episodes"] = o.episodes;
  j["max_steps"] = o.max_steps;
  j["alpha"] = o.alpha;
  j["gamma"] = o.gamma;
  j["epsilon"] = o.epsilon;
  j["glie_b"] = o.glie_b;
  j["optimistic_value"] = o.optimistic_value;
  j["window"] = o.window;
  j["seed"] = o.seed;
  j["threads"] = r.threads;
  j["seconds"] = r.seconds;
  j["partial"] = r.partial;
  nlohmann::json cs = nlohmann::json::array();
  for (const auto& c : r.configs)
    cs.push_back(
        {{"label", c.label},
         {"exploration", c.exploration},
         {"initial_value", c.initial_value},
         {"final_return", c.final_return},
         {"final_return_ci", c.final_return_ci},
         {"episodes_to_195", c.episodes_to_195 >= 0 ? nlohmann::json(c.episodes_to_195) : nullptr},
         {"greedy_length", c.greedy_length},
         {"greedy_solved_runs", c.greedy_solved_runs},
         {"steps", c.steps},
         {"mean_return", c.mean_return},
         {"moving_average", c.moving_average}});
  j["configs"] = cs;
  return j;
}

std::string cartpole_result_text(const CartPoleExperimentResult& r) {
  std::ostringstream out;
  const auto& o = r.options;
  out << fmt::format(
      "cartpole: Gymnasium CartPole constants, {} bins per variable ({} cells + END), "
      "{}-step episodes, reward +1 per step\n"
      "Q-learning, alpha {}, gamma {}; {} runs x {} episodes per configuration ({} threads, "
      "{:.1f} s)\n\n",
      o.discretisation.bins, o.discretisation.num_states() - 1, o.max_steps, num(o.alpha),
      num(o.gamma), o.runs, o.episodes, r.threads, r.seconds);
  // The moving-average return at ten points of training.
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> head{"episode"};
  for (const auto& c : r.configs) head.push_back(c.label);
  rows.push_back(head);
  const std::size_t E = r.configs.empty() ? 0 : r.configs.front().moving_average.size();
  for (int k = 1; k <= 10 && E > 0; ++k) {
    const std::size_t e = std::max<std::size_t>(1, E * static_cast<std::size_t>(k) / 10);
    std::vector<std::string> row{std::to_string(e)};
    for (const auto& c : r.configs)
      row.push_back(e <= c.moving_average.size() ? fmt::format("{:.1f}", c.moving_average[e - 1])
                                                 : "-");
    rows.push_back(row);
  }
  out << fmt::format("moving-average return ({} episodes, mean over runs)\n", o.window)
      << table(rows) << '\n';
  std::vector<std::vector<std::string>> sum{{"configuration", "last-window return (95% CI)",
                                             "first episode at 195", "greedy length",
                                             "greedy solves 200"}};
  for (const auto& c : r.configs)
    sum.push_back({c.label, fmt::format("{:.1f} ± {:.1f}", c.final_return, c.final_return_ci),
                   c.episodes_to_195 >= 0 ? std::to_string(c.episodes_to_195) : "never",
                   fmt::format("{:.1f}", c.greedy_length),
                   fmt::format("{}/{} runs", c.greedy_solved_runs, o.runs)});
  out << table(sum);
  if (r.partial) out << "\nPARTIAL: interrupted; the table covers what finished\n";
  return out.str();
}

}  // namespace mdp::lab

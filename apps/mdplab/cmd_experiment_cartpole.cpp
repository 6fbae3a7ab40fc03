// mdplab experiment cartpole: Q-learning on the tabular cart-pole, constant epsilon vs GLIE and
// zero vs optimistic initial values. The experiment itself is the library function
// mdp::problems::run_cartpole_experiment; this file only parses flags and prints.
//
// `mdplab experiment` (cmd_experiment.cpp) runs the named experiments; this file adds
// `cartpole` to it, creating the command when it is registered first.

#include <fmt/format.h>

#include <iostream>

#include "cli.hpp"
#include "commands.hpp"
#include "problems/cartpole_experiment.hpp"

namespace mdplab {

namespace {

struct CartPoleArgs {
  mdp::problems::CartPoleExperimentOptions o;
  Format format = Format::text;
};

nlohmann::json result_json(const mdp::problems::CartPoleExperimentResult& r) {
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

void print_text(const mdp::problems::CartPoleExperimentResult& r) {
  const auto& o = r.options;
  std::cout << fmt::format(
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
  std::cout << fmt::format("moving-average return ({} episodes, mean over runs)\n", o.window)
            << table(rows) << '\n';
  std::vector<std::vector<std::string>> sum{{"configuration", "last-window return (95% CI)",
                                             "first episode at 195", "greedy length",
                                             "greedy solves 200"}};
  for (const auto& c : r.configs)
    sum.push_back({c.label, fmt::format("{:.1f} ± {:.1f}", c.final_return, c.final_return_ci),
                   c.episodes_to_195 >= 0 ? std::to_string(c.episodes_to_195) : "never",
                   fmt::format("{:.1f}", c.greedy_length),
                   fmt::format("{}/{} runs", c.greedy_solved_runs, o.runs)});
  std::cout << table(sum);
  if (r.partial) std::cout << "\nPARTIAL: interrupted; the table covers what finished\n";
}

void run_cartpole(CartPoleArgs& a) {
  Progress progress("cartpole");
  a.o.progress = [&](std::int64_t done, std::int64_t total) {
    progress.update(static_cast<double>(done), static_cast<double>(total), "episodes");
    return !interrupted();
  };
  const auto r = mdp::problems::run_cartpole_experiment(a.o);
  progress.clear();
  if (a.format == Format::json)
    std::cout << result_json(r).dump(2) << '\n';
  else
    print_text(r);
  if (r.partial) exit_code() = kExitInterrupted;
}

}  // namespace

void add_experiment_cartpole_command(CLI::App& app) {
  CLI::App* experiment = nullptr;
  try {
    experiment = app.get_subcommand("experiment");
  } catch (const CLI::OptionNotFound&) {
    experiment =
        app.add_subcommand("experiment", "Named experiments that reproduce classic results");
    experiment->require_subcommand(1);
  }
  auto a = std::make_shared<CartPoleArgs>();
  auto* cmd = experiment->add_subcommand(
      "cartpole",
      "Q-learning on the tabular cart-pole: constant epsilon vs GLIE eps_k = b/(b+k), zero vs "
      "optimistic initial values, 200-step episodes, moving-average return");
  cmd->footer(
      "The default (4 configurations x 20 runs x 1000 episodes) takes a few seconds on 2 cores.\n"
      "The cart-pole is an environment, not an explicit MDP: see docs/pendulum.md.");
  auto& o = a->o;
  cmd->add_option("--bins", o.discretisation.bins, "Cells per state variable")
      ->default_val(6)
      ->check(CLI::Range(1, 30));
  cmd->add_option("--runs", o.runs, "Independent runs per configuration")
      ->default_val(20)
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--episodes", o.episodes, "Training episodes per run")
      ->default_val(1000)
      ->check(CLI::Range(std::int64_t{1}, std::int64_t{100'000'000}));
  cmd->add_option("--alpha", o.alpha, "Step size")->default_val(0.1)->check(CLI::Range(1e-9, 1.0));
  cmd->add_option("--gamma", o.gamma, "Discount")
      ->default_val(0.99)
      ->check(CLI::Range(1e-9, 0.999999));
  cmd->add_option("--epsilon", o.epsilon, "The constant epsilon")
      ->default_val(0.1)
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--glie-b", o.glie_b, "b of the GLIE schedule eps_k = b/(b+k), k = episode")
      ->default_val(100.0)
      ->check(CLI::PositiveNumber);
  cmd->add_option("--optimistic-value", o.optimistic_value,
                  "The optimistic Q0 (default 1/(1-gamma), an upper bound on every value)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--window", o.window, "Moving-average window (episodes)")
      ->default_val(100)
      ->check(CLI::Range(1, 1'000'000));
  cmd->add_option("--max-steps", o.max_steps, "Episode step limit")
      ->default_val(200)
      ->check(CLI::Range(1, 1'000'000));
  cmd->add_option("--seed", o.seed, "Seed of every random choice")->default_val(1);
  cmd->add_option("--threads", o.threads,
                  "Worker threads (0: one per core; results do not "
                  "depend on it)")
      ->default_val(0)
      ->check(CLI::Range(0, 1024));
  add_format_option(cmd, a->format);
  cmd->callback([a] { run_cartpole(*a); });
}

}  // namespace mdplab

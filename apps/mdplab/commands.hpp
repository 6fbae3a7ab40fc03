#pragma once
// Registration of each subcommand (one source file per subcommand).

#include <CLI/CLI.hpp>

namespace mdplab {

void add_solve_command(CLI::App& app);
void add_problems_command(CLI::App& app);
void add_export_command(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_learn_command(CLI::App& app);
void add_learners_command(CLI::App& app);
void add_compare_command(CLI::App& app);
void add_tour_command(CLI::App& app);
void add_pendulum_command(CLI::App& app);
// `experiment` first: `cartpole` adds itself to it as a subcommand with its own options.
void add_experiment_command(CLI::App& app);
void add_experiment_cartpole_command(CLI::App& app);
void add_walkthrough_command(CLI::App& app);
// `mdplab play`: tic-tac-toe against the computer.
void add_play_command(CLI::App& app);

}  // namespace mdplab

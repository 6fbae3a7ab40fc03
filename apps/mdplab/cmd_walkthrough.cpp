// mdplab walkthrough NAME: step-by-step narrations of the algorithms with the real numbers.
// One file per family of walkthroughs (walkthrough_*.cpp); this one registers them.

#include "commands.hpp"
#include "walkthrough.hpp"

namespace mdplab {

void add_walkthrough_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "walkthrough",
      "Step-by-step narrations of the algorithms with the real numbers (for teaching)");
  cmd->require_subcommand(1);
  add_value_iteration_walkthrough(*cmd);
  add_policy_iteration_walkthrough(*cmd);
  add_monte_carlo_walkthrough(*cmd);
  add_td0_walkthrough(*cmd);
  add_sarsa_vs_q_walkthrough(*cmd);
  add_learned_model_walkthrough(*cmd);
  cmd->footer(
      "Every walkthrough takes --steps K (show the first K steps), --format json (the same "
      "numbers as data) and --no-pager. On a terminal the text is paged: through $PAGER when it "
      "is set, otherwise with a pause after each step (Enter: next, a: all, q: quit); when the "
      "output is piped nothing waits. Run `mdplab walkthrough NAME --help` for its input.");
}

}  // namespace mdplab

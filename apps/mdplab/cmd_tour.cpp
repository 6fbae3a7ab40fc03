// mdplab tour: the lab layer's tour (mdp/lab/tour.hpp), printed section by section with a
// progress line on a terminal.

#include <fmt/format.h>

#include <iostream>
#include <memory>

#include "cli.hpp"
#include "commands.hpp"
#include "mdp/lab/render.hpp"
#include "mdp/lab/tour.hpp"

namespace mdplab {

namespace {

struct TourArgs {
  mdp::lab::TourOptions options;
  Format format = Format::text;
  CLI::App* app = nullptr;  // the whole tool, to point only at commands it has
};

// Whether the tool has subcommand `name`.
bool has_command(const CLI::App* app, const std::string& name) {
  for (const CLI::App* sub : app->get_subcommands({}))
    if (sub->get_name() == name) return true;
  return false;
}

void run_tour_command(TourArgs& a) {
  const RenderStyle detected = detect_render_style();
  a.options.style = Style{a.format == Format::text && detected.color, detected.utf8};
  a.options.has_command = [app = a.app](const std::string& name) { return has_command(app, name); };
  std::unique_ptr<Progress> progress;
  std::string shown;
  const auto on_progress = [&](const std::string& part, const std::string& stage, std::int64_t d,
                               std::int64_t t) {
    if (!progress || part != shown) {
      progress = std::make_unique<Progress>(part);
      shown = part;
    }
    if (t > 0)
      progress->update(static_cast<double>(d), static_cast<double>(t), stage);
    else
      progress->update(fmt::format("{}: {}", stage, d));
    return !interrupted();
  };
  const auto print = [&](const std::string& text) {
    progress.reset();
    std::cout << text << std::flush;
  };
  const auto result = a.format == Format::text ? run_tour(a.options, on_progress, print)
                                               : run_tour(a.options, on_progress);
  progress.reset();
  if (a.format == Format::json) std::cout << result.json.dump(2) << '\n';
  if (result.partial) exit_code() = kExitInterrupted;
}

}  // namespace

void add_tour_command(CLI::App& app) {
  auto args = std::make_shared<TourArgs>();
  args->app = &app;
  auto* cmd = app.add_subcommand(
      "tour",
      "Start here: the recycling robot, the 4×4 gridworld and the cliff walk, each solved "
      "exactly, then learnt by model-free learners measured against the exact answer; and the "
      "pendulum, solved exactly from a model learned from its simulator, beside Q(lambda)");
  cmd->add_flag("--quick", args->options.quick,
                "Fewer runs and episodes (a few seconds; for tests)");
  cmd->add_option("--seed,-s", args->options.seed, "The seed of every run")->default_val(0);
  add_threads_option(cmd, args->options.threads);
  add_format_option(cmd, args->format);
  cmd->footer("Each section ends with the commands that go deeper.");
  cmd->callback([args] { run_tour_command(*args); });
}

}  // namespace mdplab

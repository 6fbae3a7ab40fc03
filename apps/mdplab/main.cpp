// mdplab: exact solvers and model-free learners for finite MDPs.

#include <iostream>
#include <string>

#include "backend.hpp"
#include "cli.hpp"
#include "commands.hpp"
#include "mdp/model/error.hpp"

namespace {

// The command-line spelling of an option field a library error suggests changing.
std::string flag(mdp::OptionField field) {
  switch (field) {
    case mdp::OptionField::max_iterations:
      return "--max-iterations";
    case mdp::OptionField::epsilon:
      return "--epsilon";
    case mdp::OptionField::discount:
      return "--discount";
    case mdp::OptionField::max_memory_bytes:
      return "--max-memory";
    case mdp::OptionField::row_sum_tolerance:
      return "--row-tolerance";
    case mdp::OptionField::runs:
      return "--runs";
  }
  return "";
}

// The library names its option fields; the user of the CLI is told the flags that set them.
std::string flag_hint(const mdp::Error& e) {
  std::string flags;
  for (const mdp::OptionField field : e.remedies())
    flags += (flags.empty() ? "" : ", ") + flag(field);
  if (flags.empty()) return "";
  return (e.remedies().size() == 1 ? " (command-line option: " : " (command-line options: ") +
         flags + ")";
}

}  // namespace

int main(int argc, char** argv) {
  // Under MPI only rank 0 writes; PETSc's own options are kept for the petsc backend.
  mdplab::silence_secondary_ranks();
  mdplab::take_petsc_options(argc, argv);
  CLI::App app{"mdplab " MDPLAB_VERSION
               " - finite Markov decision processes: exact solvers with certified bounds, and "
               "model-free learners checked against them.\n"};
  app.require_subcommand(1);
  app.set_version_flag("--version", MDPLAB_VERSION);
  app.footer(
      "Exit codes: 0 success, 2 bad input or usage, 130 interrupted (partial result printed).\n"
      "Run `mdplab COMMAND --help` for a command's options.");
  mdplab::add_solve_command(app);
  mdplab::add_problems_command(app);
  mdplab::add_export_command(app);
  mdplab::add_convert_command(app);
  mdplab::add_evaluate_command(app);
  mdplab::add_learn_command(app);
  mdplab::add_learners_command(app);
  mdplab::add_compare_command(app);
  mdplab::add_tour_command(app);
  mdplab::add_pendulum_command(app);
  mdplab::add_experiment_command(app);  // before cartpole, which joins it as a subcommand
  mdplab::add_experiment_cartpole_command(app);
  mdplab::add_walkthrough_command(app);
  mdplab::add_play_command(app);
  mdplab::install_interrupt_handler();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "mdplab: error: " << e.what() << " (see mdplab --help)\n";
    return mdplab::kExitBadInput;
  } catch (const mdp::Error& e) {
    std::cerr << "mdplab: error: " << e.what() << flag_hint(e) << '\n';
    return mdplab::kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "mdplab: error: out of memory\n";
    return mdplab::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "mdplab: internal error: " << e.what() << '\n';
    return mdplab::kExitInternal;
  }
  return mdplab::exit_code();
}

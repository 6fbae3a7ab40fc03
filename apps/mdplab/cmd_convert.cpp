// mdplab convert: a model (a Cassandra file, a binary file or a problem) to the binary format
// .mdpb that the petsc backend reads in parallel (docs/model.md), or back to Cassandra.

#include <fmt/format.h>

#include <fstream>
#include <iostream>

#include "cli.hpp"
#include "commands.hpp"
#include "mdp/io/cassandra.hpp"
#include "mdp/io/mdpb.hpp"
#include "mdp/model/error.hpp"

namespace mdplab {

namespace {

struct ConvertArgs {
  ModelOptions model;
  std::string to;
};

void run_convert(const ConvertArgs& a) {
  const LoadedModel lm = load_model(a.model);
  print_notes(lm);
  if (mdp::is_mdpb_path(a.to)) {
    mdp::write_mdpb(lm.mdp, a.to);
  } else if (a.to.size() >= 4 && a.to.compare(a.to.size() - 4, 4, ".mdp") == 0) {
    std::ofstream out(a.to);
    if (!out) throw mdp::Error("cannot write " + a.to);
    mdp::write_cassandra(out, lm.mdp);
    if (!out.flush()) throw mdp::Error("cannot write " + a.to);
  } else {
    throw mdp::InvalidArgument("--to " + a.to +
                               ": the output must end in .mdpb (binary) or .mdp (Cassandra)");
  }
  std::cerr << fmt::format("mdplab: wrote {} ({} states, {} rows, {} nonzeros)\n", a.to,
                           lm.mdp.num_states(), lm.mdp.num_rows(), lm.mdp.num_nonzeros());
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto args = std::make_shared<ConvertArgs>();
  auto* cmd = app.add_subcommand(
      "convert",
      "Convert a model to the binary format .mdpb (read in parallel by --backend petsc) or to "
      "a Cassandra .mdp file");
  cmd->add_option("MODEL", args->model.file, "The model file (Cassandra .mdp/.pomdp or .mdpb)");
  cmd->add_option("--problem", args->model.problem,
                  "Or a problem of the library, NAME[:key=value,...] (see mdplab problems)");
  cmd->add_option("--to", args->to, "The output file: FILE.mdpb or FILE.mdp")->required();
  cmd->callback([args] { run_convert(*args); });
}

}  // namespace mdplab

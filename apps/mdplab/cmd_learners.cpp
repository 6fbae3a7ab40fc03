// mdplab learners: the catalogue of learners with their parameters, from the declarations each
// learner makes in its own source file.

#include <fmt/format.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "commands.hpp"
#include "learn_vector.hpp"
#include "learner_options.hpp"
#include "mdp/learn/learner.hpp"
#include "mdp/learn/vector_catalogue.hpp"

namespace mdplab {

namespace {

const char* kind_name(mdp::LearnerKind k) {
  return k == mdp::LearnerKind::prediction ? "prediction" : "control";
}

std::string type_name(const mdp::ParameterSpec& p) {
  if (p.type != mdp::ParameterType::choice) return mdp::to_string(p.type);
  std::string s;
  for (const auto& c : p.choices) s += (s.empty() ? "" : "|") + c;
  return s;
}

void run_learners(Format format) {
  if (format == Format::json) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& info : mdp::algorithms()) {
      nlohmann::json params = nlohmann::json::array();
      for (const auto& p : info.parameters) {
        nlohmann::json q{{"name", p.name},
                         {"type", mdp::to_string(p.type)},
                         {"default", p.default_value},
                         {"description", p.description}};
        if (!p.choices.empty()) q["choices"] = p.choices;
        params.push_back(q);
      }
      j.push_back({{"name", info.name},
                   {"title", info.title},
                   {"section", "Sutton & Barto (2nd ed.) " + info.section},
                   {"kind", kind_name(info.kind)},
                   {"episodic_only", info.episodic_only},
                   {"exploring_starts", info.needs_exploring_starts},
                   {"parameters", params}});
    }
    // The approximate learners (continuous tasks), after the tabular ones.
    for (const auto& info : mdp::vector_algorithms()) {
      nlohmann::json params = nlohmann::json::array();
      for (const auto& p : info.parameters) {
        nlohmann::json q{{"name", p.name},
                         {"type", mdp::to_string(p.type)},
                         {"default", p.default_value},
                         {"description", p.description}};
        if (!p.choices.empty()) q["choices"] = p.choices;
        params.push_back(q);
      }
      j.push_back({{"name", info.name},
                   {"title", info.title},
                   {"section", info.source},
                   {"kind", "approximate-control"},
                   {"episodic_only", false},
                   {"exploring_starts", false},
                   {"parameters", params}});
    }
    std::cout << j.dump(2) << '\n';
    return;
  }
  for (const auto& info : mdp::algorithms())
    std::cout << fmt::format("{}\n    {} (Sutton & Barto {}), {}\n{}\n", info.name, info.title,
                             info.section, kind_name(info.kind), learner_parameters_help(info));
  std::cout << "Set a parameter with its flag (mdplab learn --algo sarsa --alpha 0.5) or in a "
               "learner spec (mdplab compare --learners sarsa:alpha=0.5)\n\n"
               "Approximate learners, for the continuous tasks (mdplab learn --problem "
               "mountain-car --algo sarsa-linear --features tiles:tilings=8,tiles=8):\n\n";
  for (const auto& info : mdp::vector_algorithms())
    std::cout << fmt::format("{}\n    {} ({}), approximate control\n{}\n", info.name, info.title,
                             info.source, vector_parameters_help(info));
}

}  // namespace

std::string learner_parameters_help(const mdp::AlgorithmInfo& info) {
  std::string s;
  for (const auto& p : info.parameters)
    s += fmt::format("      --{:<15} {:<28} = {:<14} {}\n", p.name, type_name(p), p.default_value,
                     p.description);
  if (info.kind == mdp::LearnerKind::prediction)
    s += fmt::format("      --{:<15} {:<28} = {:<14} {}\n", "policy", "text", "uniform",
                     "the policy to evaluate (uniform, optimal, first, or a file)");
  return s;
}

void add_learners_command(CLI::App& app) {
  auto format = std::make_shared<Format>(Format::text);
  auto* cmd = app.add_subcommand(
      "learners", "List the learning algorithms with their parameters, types and defaults");
  add_format_option(cmd, *format);
  cmd->callback([format] { run_learners(*format); });
}

}  // namespace mdplab

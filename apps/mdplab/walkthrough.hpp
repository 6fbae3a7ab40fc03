#pragma once
// `mdplab walkthrough NAME`: the flags of each walkthrough of the lab's registry
// (mdp/lab/walkthrough_registry.hpp), and the printing of its narration — as text, paged on a
// terminal, or as JSON, honouring `--steps`.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "cli.hpp"
#include "mdp/lab/walkthrough.hpp"

namespace mdplab {

/// The output options every walkthrough takes.
struct NarrationOptions {
  std::int64_t steps = 0;  ///< --steps K: show the first K steps of each section (0: all)
  Format format = Format::text;
  bool no_pager = false;  ///< --no-pager: never pause or page
  std::string output;     ///< -o FILE: write the document there instead of to stdout
};

/// Adds `--steps`, `--format` (text, json, html), `--no-pager` and `--output` to `cmd`.
void add_narration_options(CLI::App* cmd, NarrationOptions& options);

/// Prints `n`: as JSON (the steps limited by --steps, with the totals), or as text — paged
/// when stdout and stdin are both terminals: through $PAGER when it is set, otherwise with a
/// pause after each step (Enter: next, a: all, q: quit). Never waits when piped. As html, the
/// step-through page (mdp/lab/walkthrough_page.hpp) with every step. With --output the
/// document goes to that file (never paged).
void emit(const Narration& n, const NarrationOptions& options);

}  // namespace mdplab

#pragma once
// `mdplab walkthrough NAME`: the flags of each walkthrough of the lab's registry
// (mdp/lab/walkthrough_registry.hpp), and the printing of its narration — as text, paged on a
// terminal, or as JSON, honouring `--steps`.

#include <CLI/CLI.hpp>
#include <cstdint>

#include "cli.hpp"
#include "mdp/lab/walkthrough.hpp"

namespace mdplab {

/// The output options every walkthrough takes.
struct NarrationOptions {
  std::int64_t steps = 0;  ///< --steps K: show the first K steps of each section (0: all)
  Format format = Format::text;
  bool no_pager = false;  ///< --no-pager: never pause or page
};

/// Adds `--steps`, `--format` and `--no-pager` to `cmd`.
void add_narration_options(CLI::App* cmd, NarrationOptions& options);

/// Prints `n`: as JSON (the steps limited by --steps, with the totals), or as text — paged
/// when stdout and stdin are both terminals: through $PAGER when it is set, otherwise with a
/// pause after each step (Enter: next, a: all, q: quit). Never waits when piped.
void emit(const Narration& n, const NarrationOptions& options);

}  // namespace mdplab

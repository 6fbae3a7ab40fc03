#pragma once
// Helpers for the classic-experiment tests: look up a check and require its verdict.

#include <algorithm>
#include <catch2/catch.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "mdp/lab/classic/report.hpp"

namespace mdptest {

/// Run options with `n` runs (0: the experiment's default), a seed and a thread count.
inline mdp::classic::RunOptions runs(int n, std::uint64_t seed = 0, int threads = 0) {
  mdp::classic::RunOptions o;
  if (n != 0) o.runs = n;
  o.seed = seed;
  o.threads = threads;
  return o;
}

/// The check `id` of `r` (fails the test when it is missing).
inline const mdp::classic::Check& check(const mdp::classic::Result& r, const std::string& id) {
  const mdp::classic::Check* c = r.find_check(id);
  INFO("check " << id);
  REQUIRE(c != nullptr);
  return *c;
}

/// Requires that check `id` passed, printing its numbers when it did not.
inline void require_pass(const mdp::classic::Result& r, const std::string& id) {
  const auto& c = check(r, id);
  INFO(id << ": published " << c.published << ", measured " << c.measured << "; " << c.basis);
  REQUIRE(c.pass.has_value());
  CHECK(*c.pass);
}

/// Requires that no check failed except those in `known` (documented disagreements), and that
/// the run was complete.
inline void require_no_failure(const mdp::classic::Result& r,
                               const std::vector<std::string>& known = {}) {
  CHECK_FALSE(r.partial);
  for (const auto& c : r.checks) {
    if (std::find(known.begin(), known.end(), c.id) != known.end()) continue;
    INFO(c.id << ": published " << c.published << ", measured " << c.measured << "; " << c.basis);
    CHECK(!(c.pass.has_value() && !*c.pass));
  }
}

}  // namespace mdptest

#pragma once
// Terminal rendering of grid problems: the value as a heat table and the policy as arrows,
// laid out as the book's figures are (walls, cliffs, goals, holes marked).

#include <iosfwd>
#include <string>
#include <vector>

#include "mdp/lab/format.hpp"
#include "mdp/lab/model_source.hpp"
#include "mdp/model/mdp.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/solve/solution.hpp"

namespace mdp::lab {

/// How to draw: UTF-8 glyphs or plain ASCII, ANSI colours or none.
struct RenderStyle {
  bool utf8 = true;  ///< arrows ← ↑ → ↓ and block walls; ASCII `< ^ > v` and `#` otherwise
  bool color = false;  ///< 256-colour background heat map for the values
};

/// Whether the locale is UTF-8: the first of LC_ALL, LC_CTYPE, LANG that is set and non-empty
/// names a UTF-8 codeset ("UTF-8" or "utf8", any case). Unset everywhere means the C locale.
bool locale_is_utf8();

/// The value table and policy of a grid problem as text. `value` is in maximisation form
/// (shown in the user's terms); `optimal` holds, for every state, its optimal rows (empty for
/// terminal states). `policy_title` heads the arrows (a walkthrough drawing only a greedy path
/// says so).
std::string render_grid(const mdp::Mdp& m, const mdp::problems::GridLayout& grid,
                        const std::vector<double>& value,
                        const std::vector<std::vector<mdp::RowIndex>>& optimal,
                        const RenderStyle& style,
                        const std::string& policy_title = "Policy (every optimal action)");

/// `mdplab solve --render`: draws the solution of a grid problem to `out`, or says that the
/// model has no grid layout. The policy shows every action that `mdp::optimal_actions` returns
/// with `mdp::optimal_action_tolerance(value, error_bound)` (q_values.hpp): 2·error_bound plus
/// a rounding allowance. With V within ε of V*, each Q computed from V is within γε of Q*, so
/// two truly tied actions differ by at most 2γε and are both drawn; an action drawn loses at
/// most 4ε against the best.
void render_solution(std::ostream& out, const LoadedModel& model, const mdp::Solution& solution,
                     const RenderStyle& style);

}  // namespace mdp::lab

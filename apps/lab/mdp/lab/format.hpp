#pragma once
/// @file
/// The number and table formatters every text the lab layer produces is written with: the
/// solver tables, the comparison reports, the tour and the walkthrough narrations.

#include <cstddef>
#include <string>
#include <vector>

namespace mdp::lab {

/// Formats a double the way tables show it: up to `precision` significant digits ("0" for 0).
std::string num(double x, int precision = 6);

/// Pads or aligns a table: each row is a list of cells; the first row is the header, followed
/// by a rule. Numeric-looking cells are right-aligned; widths count UTF-8 code points.
std::string table(const std::vector<std::vector<std::string>>& rows);

/// The display width of UTF-8 text: code points, with combining diacritics (U+0300–U+036F,
/// as in P̂) taking no column of their own.
std::size_t display_width(const std::string& s);

}  // namespace mdp::lab

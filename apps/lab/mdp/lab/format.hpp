#pragma once
/// @file
/// The number and table formatters every text the lab layer produces is written with: the
/// solver tables, the comparison reports, the tour and the walkthrough narrations.

#include <cstddef>
#include <cstdint>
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

/// A count with thousands separators: 198450 → "198,450".
std::string thousands(std::int64_t n);

/// A fraction as a whole percentage: 0.955 → "96%".
std::string pct(double x);

/// A CSV field: as it is, or quoted (with doubled quotes) when it holds a comma, quote or
/// newline (RFC 4180).
std::string csv_field(const std::string& s);

/// `s` padded with spaces on the right to display width `w` (unchanged when wider).
std::string pad_to(const std::string& s, std::size_t w);

/// The lines of `text`, without their newlines.
std::vector<std::string> split_lines(const std::string& text);

/// A number in a narration: `num`, except that rounding residue below 1e-12 reads as "0"
/// (never "−0" or "2.2e-16"; the JSON keeps every bit).
std::string wnum(double x, int precision = 6);

/// A reward or increment with its sign: "+3", "-2", "+0".
std::string signed_num(double x, int precision = 6);

/// `x` as a factor inside an expression: parenthesised when negative ("(-3)").
std::string factor(double x, int precision = 6);

}  // namespace mdp::lab

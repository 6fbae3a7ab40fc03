#pragma once
// Text helpers shared by the sections of `mdplab tour`: terminal styling, word wrapping and
// indentation (the tour's sections live in tour.cpp and tour_pendulum.cpp).

#include <algorithm>
#include <string>

#include "mdp/lab/format.hpp"

namespace mdp::lab {

/// Text styling of the tour: bold coloured headings and dim asides (colour only when the
/// front end says so), heavy or light rules in UTF-8 or ASCII.
struct Style {
  bool color = false;  ///< ANSI colours and weights
  bool utf8 = true;    ///< box-drawing rules; ASCII otherwise
  /// A heading (bold cyan).
  std::string heading(const std::string& s) const {
    return color ? "\033[1;36m" + s + "\033[0m" : s;
  }
  /// Bold text.
  std::string bold(const std::string& s) const { return color ? "\033[1m" + s + "\033[0m" : s; }
  /// Dim text, for asides.
  std::string dim(const std::string& s) const { return color ? "\033[2m" + s + "\033[0m" : s; }
  /// A horizontal rule of `n` columns, heavy or light.
  std::string rule(std::size_t n, bool heavy) const {
    std::string out;
    for (std::size_t i = 0; i < n; ++i) out += utf8 ? (heavy ? "━" : "─") : (heavy ? "=" : "-");
    return out;
  }
};

// Fills `text` into lines of at most `width` columns, each starting with `indent`.
inline std::string wrap(const std::string& text, std::size_t width = 88,
                        const std::string& indent = "") {
  std::string out, line = indent;
  std::size_t from = 0;
  bool first = true;
  while (from < text.size()) {
    std::size_t to = text.find(' ', from);
    if (to == std::string::npos) to = text.size();
    const std::string word = text.substr(from, to - from);
    from = to + 1;
    if (word.empty()) continue;
    if (!first && display_width(line) + 1 + display_width(word) > width) {
      out += line + "\n";
      line = indent + word;
    } else {
      line += (first ? "" : " ") + word;
    }
    first = false;
  }
  return out + line + "\n";
}

inline std::string indent_block(const std::string& block, const std::string& pad = "  ") {
  std::string out;
  std::size_t from = 0;
  while (from < block.size()) {
    const std::size_t nl = std::min(block.find('\n', from), block.size());
    const std::string line = block.substr(from, nl - from);
    out += (line.empty() ? "" : pad) + line + "\n";
    from = nl + 1;
  }
  return out;
}

}  // namespace mdp::lab

#include "mdp/lab/format.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace mdp::lab {

std::size_t display_width(const std::string& s) {
  // Count UTF-8 code points, not bytes, so arrows and box characters align; combining
  // diacritics (U+0300–U+036F, as in P̂) take no column of their own.
  std::size_t n = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    const bool combining =
        i + 1 < s.size() &&
        (c == 0xCC || (c == 0xCD && static_cast<unsigned char>(s[i + 1]) <= 0xAF));
    n += (c & 0xC0) != 0x80 && !combining;
  }
  return n;
}

std::string pad_to(const std::string& s, std::size_t w) {
  const std::size_t n = display_width(s);
  return n >= w ? s : s + std::string(w - n, ' ');
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t b = 0;
  while (b < text.size()) {
    const auto e = text.find('\n', b);
    out.push_back(text.substr(b, e == std::string::npos ? std::string::npos : e - b));
    if (e == std::string::npos) break;
    b = e + 1;
  }
  return out;
}

std::string wnum(double x, int precision) {
  // Rounding residue such as 0.4·(−3) + 0.6·2 = −2.2e-16 reads as 0 in the text: narrated
  // models have values of order 1 to 10^4.
  if (std::abs(x) < 1e-12) return "0";
  return num(x, precision);
}

std::string signed_num(double x, int precision) {
  return (x < 0 ? "" : "+") + wnum(x, precision);
}

std::string factor(double x, int precision) {
  return x < 0 ? "(" + wnum(x, precision) + ")" : wnum(x, precision);
}

std::string num(double x, int precision) {
  if (x == 0.0) return "0";
  return fmt::format("{:.{}g}", x, precision);
}

std::string table(const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows)
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (width.size() <= i) width.push_back(0);
      width[i] = std::max(width[i], display_width(row[i]));
    }
  auto numeric = [](const std::string& s) {
    if (s.empty()) return false;
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    return end && *end == '\0';
  };
  std::string out;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const auto& row = rows[r];
    std::string line;
    for (std::size_t i = 0; i < row.size(); ++i) {
      const std::size_t pad = width[i] - display_width(row[i]);
      const bool right = r > 0 && numeric(row[i]);
      if (i) line += "  ";
      if (right)
        line += std::string(pad, ' ') + row[i];
      else
        line += row[i] + (i + 1 < row.size() ? std::string(pad, ' ') : "");
    }
    out += line + '\n';
    if (r == 0) {
      std::string rule;
      for (std::size_t i = 0; i < width.size(); ++i)
        rule += (i ? "  " : "") + std::string(width[i], '-');
      out += rule + '\n';
    }
  }
  return out;
}

std::string thousands(std::int64_t n) {
  std::string s = std::to_string(n), out;
  const int lead = static_cast<int>(s.size()) % 3;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i && (static_cast<int>(i) - lead) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

std::string pct(double x) {
  return fmt::format("{:.0f}%", 100.0 * x);
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace mdp::lab

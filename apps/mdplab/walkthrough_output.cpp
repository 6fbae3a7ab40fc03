// Printing a narration: text (paged on a terminal) or JSON, with --steps.

#include <unistd.h>

#include <fmt/format.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "walkthrough.hpp"

namespace mdplab {

void add_narration_options(CLI::App* cmd, NarrationOptions& o) {
  cmd->add_option("--steps", o.steps,
                  "Show only the first K steps of each part (0: all); the conclusion is always "
                  "shown")
      ->default_val(0)
      ->check(CLI::NonNegativeNumber);
  add_format_option(cmd, o.format);
  cmd->add_flag("--no-pager", o.no_pager,
                "On a terminal, print everything at once (no $PAGER, no pauses)");
}

std::string wnum(double x, int precision) {
  // Rounding residue such as 0.4·(−3) + 0.6·2 = −2.2e-16 reads as 0 in the text (the JSON
  // keeps every bit): narrated models have values of order 1 to 10^4.
  if (std::abs(x) < 1e-12) return "0";
  return num(x, precision);
}

std::string signed_num(double x, int precision) {
  return (x < 0 ? "" : "+") + wnum(x, precision);
}

std::string factor(double x, int precision) {
  return x < 0 ? "(" + wnum(x, precision) + ")" : wnum(x, precision);
}

std::size_t text_width(const std::string& s) {
  // Code points, without the combining diacritics U+0300–U+036F (the hat of P̂).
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
  const std::size_t n = text_width(s);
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

namespace {

struct Chunk {
  std::string text;
  bool pause_after = false;
};

std::vector<Chunk> chunks_of(const Narration& n, std::int64_t limit) {
  std::vector<Chunk> out;
  out.push_back({n.intro, false});
  for (const NarrationSection& s : n.sections) {
    if (!s.heading.empty()) out.push_back({s.heading, false});
    const auto total = static_cast<std::int64_t>(s.steps.size());
    const std::int64_t shown = limit > 0 ? std::min(limit, total) : total;
    for (std::int64_t i = 0; i < shown; ++i)
      out.push_back({s.steps[static_cast<std::size_t>(i)].text, true});
    if (shown < total)
      out.push_back({fmt::format("… {} more {} not shown (--steps 0 shows all)\n\n", total - shown,
                                 total - shown == 1 && s.noun.size() > 1 && s.noun.back() == 's'
                                     ? s.noun.substr(0, s.noun.size() - 1)
                                     : s.noun),
                     false});
    if (!s.footer.empty()) out.push_back({s.footer, false});
  }
  out.push_back({n.conclusion, false});
  return out;
}

nlohmann::json to_json(const Narration& n, std::int64_t limit) {
  nlohmann::json j;
  j["walkthrough"] = n.name;
  j["setup"] = n.setup;
  for (const NarrationSection& s : n.sections) {
    const auto total = static_cast<std::int64_t>(s.steps.size());
    const std::int64_t shown = limit > 0 ? std::min(limit, total) : total;
    nlohmann::json steps = nlohmann::json::array();
    for (std::int64_t i = 0; i < shown; ++i)
      steps.push_back(s.steps[static_cast<std::size_t>(i)].data);
    j[s.key] = {{"total", total}, {"shown", shown}, {"steps", steps}};
    if (!s.summary.is_null()) j[s.key]["summary"] = s.summary;
  }
  j["result"] = n.result;
  return j;
}

// Writes to a pager process; false if it went away (the user quit it early).
bool write_all(std::FILE* f, const std::string& s) {
  return std::fwrite(s.data(), 1, s.size(), f) == s.size();
}

void page_with(const std::string& pager, const std::vector<Chunk>& chunks) {
  // A pager the user quits early closes the pipe: ignore SIGPIPE and stop writing instead.
  auto* old = std::signal(SIGPIPE, SIG_IGN);
  std::fflush(stdout);
  std::FILE* p = popen(pager.c_str(), "w");
  if (p == nullptr) {
    std::signal(SIGPIPE, old);
    for (const Chunk& c : chunks) std::cout << c.text;
    return;
  }
  for (const Chunk& c : chunks)
    if (!write_all(p, c.text)) break;
  pclose(p);
  std::signal(SIGPIPE, old);
}

// The built-in pause: after each step, wait for a line on stdin. Returns normally at the end,
// or early when the user types q (or closes stdin, or presses Ctrl-C).
void page_with_pauses(const std::vector<Chunk>& chunks) {
  bool pausing = true;
  for (std::size_t i = 0; i < chunks.size(); ++i) {
    std::cout << chunks[i].text << std::flush;
    const bool more = i + 1 < chunks.size();
    if (!(pausing && chunks[i].pause_after && more)) continue;
    std::cout << "-- Enter: next · a: all · q: quit -- " << std::flush;
    std::string line;
    const bool ok = static_cast<bool>(std::getline(std::cin, line));
    // Erase the prompt line (the user's Enter moved the cursor below it).
    std::cout << "\033[1A\r\033[K" << std::flush;
    if (!ok || interrupted()) {
      if (interrupted()) exit_code() = kExitInterrupted;
      return;
    }
    if (line == "q" || line == "Q") return;
    if (line == "a" || line == "A") pausing = false;
  }
}

}  // namespace

void emit(const Narration& n, const NarrationOptions& o) {
  if (o.format == Format::json) {
    std::cout << to_json(n, o.steps).dump(2) << '\n';
    return;
  }
  const std::vector<Chunk> chunks = chunks_of(n, o.steps);
  const bool interactive = !o.no_pager && isatty(1) != 0 && isatty(0) != 0;
  if (!interactive) {
    for (const Chunk& c : chunks) std::cout << c.text;
    std::cout << std::flush;
    return;
  }
  const char* pager = std::getenv("PAGER");
  if (pager != nullptr && *pager != '\0')
    page_with(pager, chunks);
  else
    page_with_pauses(chunks);
}

}  // namespace mdplab

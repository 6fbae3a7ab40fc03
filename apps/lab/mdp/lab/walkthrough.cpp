#include "mdp/lab/walkthrough.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "mdp/lab/format.hpp"

namespace mdp::lab {

namespace {

std::int64_t shown_of(std::int64_t total, std::int64_t limit) {
  return limit > 0 ? std::min(limit, total) : total;
}

}  // namespace

std::vector<NarrationChunk> narration_chunks(const Narration& n, std::int64_t limit) {
  std::vector<NarrationChunk> out;
  out.push_back({n.intro, false});
  for (const NarrationSection& s : n.sections) {
    if (!s.heading.empty()) out.push_back({s.heading, false});
    const auto total = static_cast<std::int64_t>(s.steps.size());
    const std::int64_t shown = shown_of(total, limit);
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

std::string narration_text(const Narration& n, std::int64_t limit) {
  std::string out;
  for (const NarrationChunk& c : narration_chunks(n, limit)) out += c.text;
  return out;
}

std::vector<std::string> computation_lines(const std::string& text) {
  std::vector<std::string> lines = split_lines(text);
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

nlohmann::json narration_json(const Narration& n, std::int64_t limit) {
  nlohmann::json j;
  j["walkthrough"] = n.name;
  j["setup"] = n.setup;
  for (const NarrationSection& s : n.sections) {
    const auto total = static_cast<std::int64_t>(s.steps.size());
    const std::int64_t shown = shown_of(total, limit);
    nlohmann::json steps = nlohmann::json::array();
    for (std::int64_t i = 0; i < shown; ++i)
      steps.push_back(s.steps[static_cast<std::size_t>(i)].data);
    j[s.key] = {{"total", total}, {"shown", shown}, {"steps", steps}};
    if (!s.summary.is_null()) j[s.key]["summary"] = s.summary;
  }
  j["result"] = n.result;
  return j;
}

}  // namespace mdp::lab

#include "mdp/problems/registry.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>

#include "mdp/model/error.hpp"
#include "mdp/problems/all.hpp"

namespace mdp::problems {

namespace {

struct Entry {
  ProblemInfo info;
  Factory factory;
};

std::vector<Entry>& entries() {
  static std::vector<Entry> e;
  return e;
}

void ensure_registered() {
  static std::once_flag once;
  std::call_once(once, [] { register_all_problems(); });
}

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

}  // namespace

Parameters::Parameters(const ProblemInfo& info, std::map<std::string, std::string> values)
    : info_(&info), values_(std::move(values)) {
  for (const auto& [key, value] : values_) {
    const bool known = std::any_of(info.parameters.begin(), info.parameters.end(),
                                   [&](const ParameterInfo& p) { return p.name == key; });
    if (!known) {
      std::string names;
      for (const auto& p : info.parameters) names += (names.empty() ? "" : ", ") + p.name;
      throw InvalidArgument("problem '" + info.name + "' has no parameter '" + key + "'" +
                            (names.empty() ? " (it takes none)" : " (parameters: " + names + ")"));
    }
  }
}

std::string Parameters::raw(std::string_view key) const {
  if (auto it = values_.find(std::string(key)); it != values_.end()) return it->second;
  for (const auto& p : info_->parameters)
    if (p.name == key) return p.default_value;
  throw InvalidArgument("problem '" + info_->name + "' reads undeclared parameter '" +
                        std::string(key) + "'");
}

double Parameters::real(std::string_view key) const {
  const std::string v = raw(key);
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || ptr != v.data() + v.size() || !std::isfinite(x))
    throw InvalidArgument("problem '" + info_->name + "': parameter '" + std::string(key) +
                          "' must be a number, got '" + v + "'");
  return x;
}

long long Parameters::integer(std::string_view key) const {
  const std::string v = raw(key);
  long long x = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (ec != std::errc() || ptr != v.data() + v.size())
    throw InvalidArgument("problem '" + info_->name + "': parameter '" + std::string(key) +
                          "' must be an integer, got '" + v + "'");
  return x;
}

bool Parameters::boolean(std::string_view key) const {
  const std::string v = raw(key);
  if (v == "true" || v == "1" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "0" || v == "no" || v == "off") return false;
  throw InvalidArgument("problem '" + info_->name + "': parameter '" + std::string(key) +
                        "' must be true or false, got '" + v + "'");
}

std::string Parameters::text(std::string_view key) const {
  return raw(key);
}

std::string to_text(double x) {
  char buf[32];
  // Whole numbers print as integers ("10", not the shorter round-tripping "1e+01").
  if (std::abs(x) < 1e15 && x == std::trunc(x)) {
    std::snprintf(buf, sizeof buf, "%.0f", x);
    return buf;
  }
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

void register_problem(ProblemInfo info, Factory factory) {
  for (const auto& e : entries())
    if (e.info.name == info.name)
      throw InvalidArgument("problem '" + info.name + "' is registered twice");
  entries().push_back({std::move(info), std::move(factory)});
}

std::vector<ProblemInfo> list_problems() {
  ensure_registered();
  std::vector<ProblemInfo> out;
  for (const auto& e : entries()) out.push_back(e.info);
  std::sort(out.begin(), out.end(),
            [](const ProblemInfo& a, const ProblemInfo& b) { return a.name < b.name; });
  return out;
}

const ProblemInfo& problem_info(std::string_view name) {
  ensure_registered();
  for (const auto& e : entries())
    if (e.info.name == name) return e.info;
  std::string names;
  for (const auto& p : list_problems()) names += (names.empty() ? "" : ", ") + p.name;
  throw InvalidArgument("unknown problem '" + std::string(name) + "' (known problems: " + names +
                        ")");
}

Problem make_problem(std::string_view spec) {
  ensure_registered();
  const auto colon = spec.find(':');
  const std::string name = trim(spec.substr(0, colon));
  const ProblemInfo& info = problem_info(name);
  std::map<std::string, std::string> values;
  if (colon != std::string_view::npos) {
    std::string_view rest = spec.substr(colon + 1);
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      const std::string_view item = rest.substr(0, comma);
      const auto eq = item.find('=');
      if (eq == std::string_view::npos)
        throw InvalidArgument("problem '" + name + "': expected key=value, got '" +
                              std::string(item) + "'");
      const std::string key = trim(item.substr(0, eq));
      if (!values.emplace(key, trim(item.substr(eq + 1))).second)
        throw InvalidArgument("problem '" + name + "': parameter '" + key + "' is given twice");
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
  }
  Parameters params(info, std::move(values));
  for (const auto& e : entries())
    if (e.info.name == name) return e.factory(params);
  throw InvalidArgument("unknown problem '" + name + "'");
}

}  // namespace mdp::problems

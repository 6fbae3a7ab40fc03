#include "mdp/util/parameters.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>

#include "mdp/model/error.hpp"

namespace mdp {

namespace {

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return std::string(s);
}

std::optional<double> parse_real(std::string_view v) {
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || ptr != v.data() + v.size() || !std::isfinite(x))
    return std::nullopt;
  return x;
}

std::optional<long long> parse_integer(std::string_view v) {
  long long x = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc() || ptr != v.data() + v.size()) return std::nullopt;
  return x;
}

std::optional<bool> parse_boolean(std::string_view v) {
  if (v == "true" || v == "1" || v == "yes" || v == "on") return true;
  if (v == "false" || v == "0" || v == "no" || v == "off") return false;
  return std::nullopt;
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : ", ") + i;
  return s;
}

}  // namespace

const char* to_string(ParameterType type) noexcept {
  switch (type) {
    case ParameterType::text:
      return "text";
    case ParameterType::real:
      return "real";
    case ParameterType::integer:
      return "integer";
    case ParameterType::boolean:
      return "boolean";
    case ParameterType::choice:
      return "choice";
  }
  return "text";
}

ParameterSpec real_parameter(std::string name, std::string default_value, std::string description,
                             double lo, double hi) {
  ParameterSpec p{std::move(name), std::move(default_value), std::move(description),
                  ParameterType::real};
  p.check = [lo, hi](std::string_view v) -> std::optional<std::string> {
    const double x = *parse_real(v);
    if (x >= lo && x <= hi) return std::nullopt;
    char buf[96];
    std::snprintf(buf, sizeof buf, "must be in [%g, %g]", lo, hi);
    return std::string(buf);
  };
  return p;
}

ParameterSpec integer_parameter(std::string name, std::string default_value,
                                std::string description, long long lo) {
  ParameterSpec p{std::move(name), std::move(default_value), std::move(description),
                  ParameterType::integer};
  p.check = [lo](std::string_view v) -> std::optional<std::string> {
    if (*parse_integer(v) >= lo) return std::nullopt;
    return "must be at least " + std::to_string(lo);
  };
  return p;
}

ParameterSpec choice_parameter(std::string name, std::string default_value, std::string description,
                               std::vector<std::string> choices) {
  ParameterSpec p{std::move(name), std::move(default_value), std::move(description),
                  ParameterType::choice};
  p.choices = std::move(choices);
  return p;
}

ParameterValues parse_parameter_list(std::string_view owner, std::string_view rest) {
  ParameterValues values;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string_view item = rest.substr(0, comma);
    const auto eq = item.find('=');
    if (eq == std::string_view::npos)
      throw InvalidArgument(std::string(owner) + ": expected key=value, got '" + std::string(item) +
                            "'");
    const std::string key = trim(item.substr(0, eq));
    if (!values.emplace(key, trim(item.substr(eq + 1))).second)
      throw InvalidArgument(std::string(owner) + ": parameter '" + key + "' is given twice");
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return values;
}

const ParameterSpec* find_parameter(const std::vector<ParameterSpec>& specs, std::string_view key) {
  for (const auto& p : specs)
    if (p.name == key) return &p;
  return nullptr;
}

std::string parameter_names(const std::vector<ParameterSpec>& specs) {
  std::vector<std::string> names;
  for (const auto& p : specs) names.push_back(p.name);
  return join(names);
}

ParameterSet::ParameterSet(std::string owner, const std::vector<ParameterSpec>& specs,
                           ParameterValues values)
    : owner_(std::move(owner)), specs_(&specs), values_(std::move(values)) {
  for (const auto& [key, value] : values_) {
    const ParameterSpec* p = find_parameter(specs, key);
    if (!p) {
      const std::string names = parameter_names(specs);
      throw InvalidArgument(owner_ + " has no parameter '" + key + "'" +
                            (names.empty() ? " (it takes none)" : " (parameters: " + names + ")"));
    }
    // Typed declarations are checked now, so that a bad value is refused before any work.
    std::string expected;
    switch (p->type) {
      case ParameterType::text:
        break;
      case ParameterType::real:
        if (!parse_real(value)) expected = "a number";
        break;
      case ParameterType::integer:
        if (!parse_integer(value)) expected = "an integer";
        break;
      case ParameterType::boolean:
        if (!parse_boolean(value)) expected = "true or false";
        break;
      case ParameterType::choice: {
        bool ok = false;
        for (const auto& c : p->choices) ok |= c == value;
        if (!ok) expected = "one of " + join(p->choices);
        break;
      }
    }
    if (!expected.empty())
      throw InvalidArgument(owner_ + ": parameter '" + key + "' must be " + expected + ", got '" +
                            value + "'");
    if (p->check)
      if (auto why = p->check(value))
        throw InvalidArgument(owner_ + ": parameter '" + key + "' " + *why + ", got '" + value +
                              "'");
  }
}

const ParameterSpec& ParameterSet::spec(std::string_view key) const {
  if (const ParameterSpec* p = find_parameter(*specs_, key)) return *p;
  throw InvalidArgument(owner_ + " reads undeclared parameter '" + std::string(key) + "'");
}

std::string ParameterSet::raw(std::string_view key) const {
  if (auto it = values_.find(std::string(key)); it != values_.end()) return it->second;
  return spec(key).default_value;
}

double ParameterSet::real(std::string_view key) const {
  const std::string v = raw(key);
  if (auto x = parse_real(v)) return *x;
  throw InvalidArgument(owner_ + ": parameter '" + std::string(key) + "' must be a number, got '" +
                        v + "'");
}

long long ParameterSet::integer(std::string_view key) const {
  const std::string v = raw(key);
  if (auto x = parse_integer(v)) return *x;
  throw InvalidArgument(owner_ + ": parameter '" + std::string(key) +
                        "' must be an integer, got '" + v + "'");
}

bool ParameterSet::boolean(std::string_view key) const {
  const std::string v = raw(key);
  if (auto x = parse_boolean(v)) return *x;
  throw InvalidArgument(owner_ + ": parameter '" + std::string(key) +
                        "' must be true or false, got '" + v + "'");
}

std::string ParameterSet::text(std::string_view key) const {
  return raw(key);
}

}  // namespace mdp

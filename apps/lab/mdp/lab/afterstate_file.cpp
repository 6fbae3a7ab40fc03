#include "mdp/lab/afterstate_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "mdp/model/error.hpp"

namespace mdp::lab {

std::string afterstate_values_text(const Mdp& m, const AfterstateMap& map,
                                   const std::vector<double>& q, const std::string& comment) {
  if (q.size() != static_cast<std::size_t>(m.num_rows()) || map.row_afterstate.size() != q.size())
    throw InvalidArgument("afterstate values: one value per row of the model is needed");
  std::vector<char> seen(map.names.size(), 0);
  std::vector<double> w(map.names.size(), 0.0);
  for (std::size_t k = 0; k < q.size(); ++k) {
    const auto b = static_cast<std::size_t>(map.row_afterstate[k]);
    seen[b] = 1;
    w[b] = q[k];
  }
  std::string out;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) out += "# " + line + "\n";
  out += "# afterstate value\n";
  for (std::size_t b = 0; b < w.size(); ++b)
    if (seen[b]) out += fmt::format("{} {:.17g}\n", map.names[b], w[b]);
  return out;
}

std::map<std::string, double> read_afterstate_values(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidArgument("cannot read the afterstate values file '" + path + "'");
  std::map<std::string, double> out;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string name, value, extra;
    if (!(words >> name >> value) || (words >> extra))
      throw ParseError(path, number, "expected 'AFTERSTATE VALUE', got '" + line + "'");
    double v = 0.0;
    try {
      std::size_t used = 0;
      v = std::stod(value, &used);
      if (used != value.size()) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw ParseError(path, number, "the value '" + value + "' is not a number");
    }
    if (!std::isfinite(v)) throw ParseError(path, number, "the value is not finite");
    if (!out.emplace(name, v).second)
      throw ParseError(path, number, "afterstate " + name + " is given twice");
  }
  if (out.empty()) throw InvalidArgument("the afterstate values file '" + path + "' is empty");
  return out;
}

}  // namespace mdp::lab

#include "mdp/model/error.hpp"

#include <utility>

namespace mdp {

namespace {
std::string located(const std::string& file, std::size_t line, const std::string& message) {
  if (line == 0) return file + ": " + message;
  return file + ":" + std::to_string(line) + ": " + message;
}
}  // namespace

std::string to_string(OptionField field) {
  switch (field) {
    case OptionField::max_iterations:
      return "max_iterations";
    case OptionField::epsilon:
      return "epsilon";
    case OptionField::discount:
      return "discount";
    case OptionField::max_memory_bytes:
      return "max_memory_bytes";
    case OptionField::row_sum_tolerance:
      return "row_sum_tolerance";
    case OptionField::runs:
      return "runs";
  }
  return "?";
}

ParseError::ParseError(std::string file, std::size_t line, std::string message,
                       std::vector<OptionField> remedies)
    : Error(located(file, line, message), std::move(remedies)),
      file_(std::move(file)),
      line_(line),
      message_(std::move(message)) {}

}  // namespace mdp

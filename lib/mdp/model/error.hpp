#pragma once
/// @file
/// The exceptions the library throws. Every message is written for the user who must fix the
/// input: it names the file and line, or the state and action, and what is wrong.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mdp {

/// A field of the library's option structs that the user may change to get past an error.
/// Messages name the field; a front end that spells it otherwise (the CLI's flags) maps it.
enum class OptionField {
  max_iterations,     ///< `SolveOptions::max_iterations`
  epsilon,            ///< `SolveOptions::epsilon`
  discount,           ///< `CassandraReadOptions::discount`
  max_memory_bytes,   ///< `CassandraReadOptions::max_memory_bytes`
  row_sum_tolerance,  ///< `CassandraReadOptions::row_sum_tolerance`
  runs                ///< `classic::RunOptions::runs`
};

/// The field's name as the library spells it ("max_iterations", "max_memory_bytes", ...).
std::string to_string(OptionField field);

/// Base class of every exception thrown by mdplab's library.
class Error : public std::runtime_error {
 public:
  /// @param message what is wrong and what to do, in the library's terms
  /// @param remedies the option fields whose change would get past the error (none: the input
  ///        itself must change)
  explicit Error(const std::string& message, std::vector<OptionField> remedies = {})
      : std::runtime_error(message), remedies_(std::move(remedies)) {}

  /// The option fields the message suggests changing, in the order it names them.
  const std::vector<OptionField>& remedies() const noexcept { return remedies_; }

 private:
  std::vector<OptionField> remedies_;
};

/// Text input that cannot be read: a model file, a map, a policy file.
/// `what()` is `"FILE:LINE: MESSAGE"` (or `"FILE: MESSAGE"` when no line applies).
class ParseError : public Error {
 public:
  /// @param file   the file name as the user gave it
  /// @param line   1-based line number, or 0 when the error concerns the whole file
  /// @param message what is wrong, without the location
  /// @param remedies the option fields whose change would get past the error
  ParseError(std::string file, std::size_t line, std::string message,
             std::vector<OptionField> remedies = {});

  /// The file name as the user gave it.
  const std::string& file() const noexcept { return file_; }
  /// The 1-based line number (0 when the error concerns the whole file).
  std::size_t line() const noexcept { return line_; }
  /// The message without the location prefix.
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string message_;
};

/// A model that violates an invariant: a probability that is negative or NaN, a row that does
/// not sum to one, an index out of range, a discount outside (0, 1], a non-finite reward.
class ModelError : public Error {
 public:
  using Error::Error;
};

/// A solver that cannot return a certified answer: an iteration cap reached, a total-reward
/// problem whose value is unbounded, a state that can never terminate.
class SolverError : public Error {
 public:
  using Error::Error;
};

/// An argument that is out of its domain (a bad parameter, an unknown name).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

}  // namespace mdp

#pragma once
/// @file
/// Declared parameters: one mechanism for everything that takes named settings (learners,
/// problems). A parameter is declared once — name, default, one-line description, type and an
/// optional domain check — and a set of given `key=value` pairs is validated against the
/// declarations: an unknown key (one the owner would ignore) is refused with the owner's name
/// and the keys it accepts, a malformed or out-of-domain value with what was expected.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mdp {

/// How a parameter's text is read.
enum class ParameterType {
  text,     ///< free text, read as the owner asks (typed reads check it then)
  real,     ///< a finite real number
  integer,  ///< an integer
  boolean,  ///< true/false, 1/0, yes/no, on/off
  choice    ///< one of `ParameterSpec::choices`
};

/// The name of a type, as listed ("real", "integer", …).
const char* to_string(ParameterType type) noexcept;

/// One declared parameter.
struct ParameterSpec {
  ParameterSpec() = default;
  /// A parameter `name` with its default and one-line description (and, optionally, its type,
  /// its choices and a domain check): problems declare theirs as `{name, default, description}`.
  ParameterSpec(std::string name_, std::string default_value_, std::string description_,
                ParameterType type_ = ParameterType::text, std::vector<std::string> choices_ = {},
                std::function<std::optional<std::string>(std::string_view)> check_ = {})
      : name(std::move(name_)),
        default_value(std::move(default_value_)),
        description(std::move(description_)),
        type(type_),
        choices(std::move(choices_)),
        check(std::move(check_)) {}

  std::string name;                          ///< the key in `key=value`
  std::string default_value;                 ///< the default, as text
  std::string description;                   ///< one line
  ParameterType type = ParameterType::text;  ///< how the value is read and validated
  std::vector<std::string> choices;          ///< the allowed values of a `choice`
  /// Optional domain check of a well-typed value: nothing if it is acceptable, else what it
  /// must be ("must be in [0, 1]").
  std::function<std::optional<std::string>(std::string_view value)> check;
};

/// A real parameter in [lo, hi].
ParameterSpec real_parameter(std::string name, std::string default_value, std::string description,
                             double lo, double hi);
/// An integer parameter of at least `lo`.
ParameterSpec integer_parameter(std::string name, std::string default_value,
                                std::string description, long long lo);
/// A choice among `choices` (the first is not implied to be the default).
ParameterSpec choice_parameter(std::string name, std::string default_value, std::string description,
                               std::vector<std::string> choices);

/// The given values, by key.
using ParameterValues = std::map<std::string, std::string>;

/// Parses `key=value,key=value` (spaces around keys and values are trimmed); throws
/// `InvalidArgument` naming `owner` for an item without '=' or a key given twice.
ParameterValues parse_parameter_list(std::string_view owner, std::string_view text);

/// Values given to one owner, validated against its declarations, with typed access (the
/// declared default when a key was not given).
class ParameterSet {
 public:
  /// Validates `values` against `specs` for `owner` (e.g. "problem 'cliff-walk'", "learner
  /// 'sarsa'"): throws `InvalidArgument` for a key that is not declared (naming the accepted
  /// keys), or a value that is not of its declared type or fails its domain check. `specs` must
  /// outlive the set.
  ParameterSet(std::string owner, const std::vector<ParameterSpec>& specs, ParameterValues values);

  /// The value of `key` as a real number.
  double real(std::string_view key) const;
  /// The value of `key` as an integer.
  long long integer(std::string_view key) const;
  /// The value of `key` as a boolean (`true/false/1/0/yes/no/on/off`).
  bool boolean(std::string_view key) const;
  /// The value of `key` as text.
  std::string text(std::string_view key) const;
  /// Whether `key` was given explicitly.
  bool given(std::string_view key) const { return values_.count(std::string(key)) != 0; }
  /// The values given explicitly.
  const ParameterValues& values() const noexcept { return values_; }
  /// Who the parameters are for, as in messages.
  const std::string& owner() const noexcept { return owner_; }
  /// The declarations.
  const std::vector<ParameterSpec>& specs() const noexcept { return *specs_; }

 private:
  const ParameterSpec& spec(std::string_view key) const;
  std::string raw(std::string_view key) const;
  std::string owner_;
  const std::vector<ParameterSpec>* specs_;
  ParameterValues values_;
};

/// The declaration of `key` in `specs`, or null.
const ParameterSpec* find_parameter(const std::vector<ParameterSpec>& specs, std::string_view key);

/// "a, b, c": the names of `specs`, for messages.
std::string parameter_names(const std::vector<ParameterSpec>& specs);

}  // namespace mdp

#pragma once
/// @file
/// The named walkthroughs: each has a name, a one-line description, notes for its help, and
/// the options it declares — each bound to a field of its typed options struct, whose default
/// member values are the defaults. A front end lists the options, lets the user set them and
/// asks for the narration. Adding a walkthrough is one file (its options, its declarations and
/// its narration) and one line in walkthrough_registry.cpp.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "mdp/lab/model_source.hpp"
#include "mdp/lab/render.hpp"
#include "mdp/lab/walkthrough.hpp"

namespace mdp::lab {

/// A bound a front end checks on a numeric option before the narration (which checks again).
enum class OptionBound { any, positive, non_negative };

/// A model option: a file or a problem spec, with the file reader's settings; the walkthrough
/// narrates `default_problem` when neither is given.
struct ModelSourceField {
  ModelSource* source = nullptr;  ///< the field it sets
  std::string default_problem;    ///< the problem spec used when no model is given
};

/// An option given as text and parsed by the walkthrough (e.g. `auto` or an episode number).
struct ParsedField {
  std::function<void(const std::string&)> parse;  ///< parses the text into the field
  std::string default_text;                       ///< the default, as the user would write it
};

/// The field an option sets. `RenderStyle` is no user option: the front end sets it to the
/// style of its output (UTF-8 or not, colours or not).
using OptionField =
    std::variant<double*, int*, std::int64_t*, std::uint64_t*, std::string*,
                 std::vector<std::string>*, ModelSourceField, ParsedField, RenderStyle*>;

/// One option of a walkthrough.
struct WalkthroughOption {
  /// Its names: flags "--seed,-s", or a word without dashes for the positional arguments
  /// ("episodes"); empty for a `RenderStyle`.
  std::string names;
  std::string description;               ///< one line of help
  OptionField field;                     ///< the field it sets
  bool show_default = true;              ///< whether help shows the field's default value
  OptionBound bound = OptionBound::any;  ///< numbers: the values accepted
  char delimiter = '\0';                 ///< lists: a character that also separates values ("a,b")
};

/// A walkthrough ready to run: a fresh options struct with its defaults, the options bound to
/// its fields, and the narration of whatever they hold when `narrate` is called.
struct WalkthroughSetup {
  std::vector<WalkthroughOption> options;  ///< the declared options, bound to the struct
  std::function<Narration()> narrate;      ///< narrates with the options as set
};

/// A named walkthrough.
struct WalkthroughInfo {
  std::string name;                         ///< the name (`value-iteration`)
  std::string description;                  ///< one line
  std::string notes;                        ///< a paragraph for its help: inputs and defaults
  std::function<WalkthroughSetup()> setup;  ///< a fresh setup with the default options
};

/// The entry of a walkthrough with options struct `Options`: `declare` binds its options to a
/// struct, `narrate` narrates one.
template <class Options>
WalkthroughInfo make_walkthrough(std::string name, std::string description, std::string notes,
                                 std::vector<WalkthroughOption> (*declare)(Options&),
                                 Narration (*narrate)(const Options&)) {
  return {std::move(name), std::move(description), std::move(notes), [declare, narrate] {
            auto options = std::make_shared<Options>();
            return WalkthroughSetup{declare(*options),
                                    [options, narrate] { return narrate(*options); }};
          }};
}

/// Every walkthrough, in the order of the book (dynamic programming, prediction, control,
/// models).
const std::vector<WalkthroughInfo>& walkthroughs();

/// The walkthrough called `name`; throws `InvalidArgument` listing the known names if unknown.
const WalkthroughInfo& find_walkthrough(std::string_view name);

}  // namespace mdp::lab

#include "mdp/lab/walkthrough_input.hpp"

#include <charconv>
#include <cmath>
#include <fstream>

#include "mdp/model/error.hpp"

namespace mdp::lab {

namespace {

// Errors name the line: a ParseError for a file, "argument N" for the command line.
[[noreturn]] void fail(const InputLine& where, const std::string& file, std::size_t line,
                       const std::string& message) {
  if (!file.empty()) throw mdp::ParseError(file, line, message);
  throw mdp::InvalidArgument(where.origin + " '" + where.text + "': " + message);
}

std::string trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r'))
    s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return std::string(s);
}

// A Unicode minus (U+2212, as printed in the book) reads as '-'.
std::string ascii_minus(std::string s) {
  const std::string minus = "\xE2\x88\x92";
  for (std::size_t p; (p = s.find(minus)) != std::string::npos;) s.replace(p, minus.size(), "-");
  return s;
}

bool parse_number(const std::string& text, double& x) {
  std::string_view t = text;
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty() || t.front() == '+') return false;
  const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(x);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> f;
  std::string_view t = line;
  for (;;) {
    const auto comma = t.find(',');
    f.push_back(trim(t.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    t.remove_prefix(comma + 1);
  }
  return f;
}

struct Source {
  std::vector<InputLine> lines;
  std::vector<std::size_t> line_numbers;  // 1-based file line numbers (files only)
  std::string file;                       // empty for arguments
};

Source read_source(const std::vector<std::string>& args, const std::string& file,
                   const std::vector<std::string>& defaults, const char* what) {
  Source src;
  if (!args.empty() && !file.empty())
    throw mdp::InvalidArgument(std::string("give the ") + what +
                               " on the command line or with --file, not both");
  if (!file.empty()) {
    std::ifstream in(file);
    if (!in) throw mdp::ParseError(file, 0, "cannot open the file");
    src.file = file;
    std::string raw;
    for (std::size_t n = 1; std::getline(in, raw); ++n) {
      const auto hash = raw.find('#');
      const std::string text = trim(std::string_view(raw).substr(0, hash));
      if (text.empty()) continue;
      src.lines.push_back({text, file + ":" + std::to_string(n)});
      src.line_numbers.push_back(n);
    }
    if (src.lines.empty())
      throw mdp::ParseError(file, 0, std::string("no ") + what + " in the file");
    return src;
  }
  const auto& items = args.empty() ? defaults : args;
  for (std::size_t i = 0; i < items.size(); ++i) {
    src.lines.push_back(
        {trim(items[i]), (args.empty() ? "example " : "argument ") + std::to_string(i + 1)});
    src.line_numbers.push_back(i + 1);
  }
  return src;
}

class StateNames {
 public:
  explicit StateNames(std::vector<std::string>& names) : names_(names) {}
  // The index of a state field; errors say why a field cannot be a state.
  mdp::StateIndex index(const std::string& name, std::size_t field, std::string& error) {
    double x = 0.0;
    if (name.empty()) {
      error = "field " + std::to_string(field) + " is empty (a state name was expected)";
      return -1;
    }
    if (parse_number(name, x)) {
      error = "field " + std::to_string(field) + " is '" + name +
              "', a number where a state name was expected (the format is "
              "state,reward,state,reward,...)";
      return -1;
    }
    if (name == "terminal") {
      error =
          "field " + std::to_string(field) + ": 'terminal' is reserved for the end of an episode";
      return -1;
    }
    for (std::size_t s = 0; s < names_.size(); ++s)
      if (names_[s] == name) return static_cast<mdp::StateIndex>(s);
    names_.push_back(name);
    return static_cast<mdp::StateIndex>(names_.size() - 1);
  }

 private:
  std::vector<std::string>& names_;
};

// Parses the fields of one episode line; returns an error message or "".
std::string parse_episode(const std::vector<std::string>& f, StateNames& names,
                          mdp::RecordedEpisode& ep) {
  if (f.size() < 2 || f.size() % 2 != 0)
    return "an episode is state,reward,state,reward,...,state,reward (an even number of fields, "
           "ending with a reward); this line has " +
           std::to_string(f.size()) + (f.size() == 1 ? " field" : " fields");
  for (std::size_t i = 0; i < f.size(); i += 2) {
    std::string error;
    const mdp::StateIndex s = names.index(f[i], i + 1, error);
    if (s < 0) return error;
    double r = 0.0;
    if (!parse_number(f[i + 1], r))
      return "field " + std::to_string(i + 2) + " is '" + f[i + 1] +
             "', not a number: the reward after state '" + f[i] + "' was expected";
    ep.states.push_back(s);
    ep.rewards.push_back(r);
  }
  return "";
}

}  // namespace

EpisodeInput read_episodes(const std::vector<std::string>& args, const std::string& file,
                           const std::vector<std::string>& defaults) {
  const Source src = read_source(args, file, defaults, "episodes");
  EpisodeInput in;
  StateNames names(in.states);
  for (std::size_t i = 0; i < src.lines.size(); ++i) {
    const InputLine& l = src.lines[i];
    mdp::RecordedEpisode ep;
    const std::string error = parse_episode(split_fields(ascii_minus(l.text)), names, ep);
    if (!error.empty()) fail(l, src.file, src.line_numbers[i], error);
    in.episodes.push_back(std::move(ep));
    in.lines.push_back(l);
  }
  return in;
}

TransitionInput read_transitions(const std::vector<std::string>& args, const std::string& file,
                                 const std::vector<std::string>& defaults) {
  const Source src = read_source(args, file, defaults, "transitions");
  TransitionInput in;
  StateNames names(in.states);
  for (std::size_t i = 0; i < src.lines.size(); ++i) {
    const InputLine& l = src.lines[i];
    const auto f = split_fields(ascii_minus(l.text));
    if (f.size() == 3) {
      std::string error;
      mdp::ObservedStep st;
      st.state = names.index(f[0], 1, error);
      if (st.state < 0) fail(l, src.file, src.line_numbers[i], error);
      if (!parse_number(f[1], st.reward))
        fail(l, src.file, src.line_numbers[i],
             "field 2 is '" + f[1] + "', not a number: a transition is state,reward,next-state");
      if (f[2] == "terminal") {
        st.terminal = true;
      } else {
        st.next = names.index(f[2], 3, error);
        if (st.next < 0) fail(l, src.file, src.line_numbers[i], error);
      }
      in.steps.push_back(st);
      in.lines.push_back(l);
      continue;
    }
    if (f.size() % 2 != 0)
      fail(l, src.file, src.line_numbers[i],
           "a line is a transition state,reward,next-state (3 fields) or an episode "
           "state,reward,...,state,reward (an even number of fields); this one has " +
               std::to_string(f.size()) + " fields");
    mdp::RecordedEpisode ep;
    const std::string error = parse_episode(f, names, ep);
    if (!error.empty()) fail(l, src.file, src.line_numbers[i], error);
    for (std::size_t t = 0; t < ep.states.size(); ++t) {
      const bool last = t + 1 == ep.states.size();
      in.steps.push_back({ep.states[t], ep.rewards[t], last ? 0 : ep.states[t + 1], last});
      in.lines.push_back(l);
    }
  }
  return in;
}

std::string input_format_help(bool transitions) {
  std::string h =
      "Input: one episode per command-line argument, or per line of --file FILE.\n"
      "  An episode is S0,R1,S1,R2,...,S(T-1),RT: state, reward, state, reward, ..., ending\n"
      "  with a reward, after which the episode ends in the terminal state. Example:\n"
      "  A,-2,B,+3,A,-2 is A -(-2)-> B -(+3)-> A -(-2)-> terminal.\n";
  if (transitions)
    h += "  A line may also be one transition S,R,S' (three fields); S' may be `terminal`.\n"
         "  Example: A,+3,A  A,-2,B  B,+1,terminal (the same as the episode A,+3,A,-2,B,+1).\n";
  h += "  Fields are separated by commas (spaces around them are ignored). A state is any name\n"
       "  that is not a number and not `terminal`; a reward is a number such as -2, +3, 0.5 or\n"
       "  1e-3 (a Unicode minus reads as '-'). In a file, blank lines are skipped and '#' starts\n"
       "  a comment. A bad line is reported as FILE:LINE (or argument N) and exits with code 2.";
  return h;
}

}  // namespace mdp::lab

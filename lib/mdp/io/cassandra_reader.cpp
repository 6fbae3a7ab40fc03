// The Cassandra MDP/POMDP reader. The grammar and semantics follow pomdp-solve's parser
// (src/mdp/parser.y, imm-reward.c, mdp.c); mdplab's deliberate leniencies are listed in
// docs/cassandra-format.md and each one is reported as a warning when it is used.

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>

#include "mdp/io/cassandra.hpp"
#include "mdp/io/cassandra_lexer.hpp"
#include "mdp/model/error.hpp"

namespace mdp {

namespace {

using cassandra::Lexer;
using cassandra::Token;
using cassandra::TokenKind;

constexpr int kWildcard = -1;

bool is_reserved(std::string_view w) {
  static constexpr std::string_view words[] = {
      "discount", "values",   "states", "actions", "observations", "T",       "O",       "R",
      "uniform",  "identity", "reward", "cost",    "start",        "include", "exclude", "reset"};
  return std::find(std::begin(words), std::end(words), w) != std::end(words);
}

std::string fmt_g(double x, int precision = 6) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", precision, x);
  return buf;
}

/// One dimension of the model (states, actions or observations): its size and names.
struct Dimension {
  const char* what = "";  // "state", "action", "observation"
  int size = 0;
  std::vector<std::string> names;
  std::unordered_map<std::string, int> index;
  std::size_t line = 0;  // where it was declared (0: not declared)
};

/// An R: statement, kept until the transitions are final (rewards only matter where T > 0).
struct RewardStatement {
  int a = kWildcard, s = kWildcard, next = kWildcard, obs = kWildcard;
  int parts = 1;  // how many of a, s, next, obs were given
  std::vector<double> values;
  std::size_t line = 0;
};

class Reader {
 public:
  Reader(std::string_view text, const std::string& name, const CassandraReadOptions& options)
      : lex_(text, name), file_(name), opt_(options) {
    states_.what = "state";
    actions_.what = "action";
    observations_.what = "observation";
    advance();
  }

  CassandraModel read();

 private:
  // ---- tokens -------------------------------------------------------------------------
  void advance() { tok_ = lex_.next(); }
  [[noreturn]] void fail(std::size_t line, const std::string& message,
                         std::vector<OptionField> remedies = {}) const {
    throw ParseError(file_, line, message, std::move(remedies));
  }
  [[noreturn]] void fail_here(const std::string& message) const { fail(tok_.line, message); }
  bool at_word(std::string_view w) const { return tok_.kind == TokenKind::name && tok_.text == w; }
  bool at_number() const { return tok_.kind == TokenKind::integer || tok_.kind == TokenKind::real; }
  void expect_colon(const std::string& after) {
    if (tok_.kind != TokenKind::colon)
      fail_here("expected ':' after " + after + ", found " + cassandra::describe(tok_));
    advance();
  }
  bool at_statement_start() const {
    return tok_.kind == TokenKind::end || at_word("T") || at_word("O") || at_word("R");
  }

  double parse_double(const Token& t) const {
    double x = 0.0;
    const char* b = t.text.data();
    const char* e = b + t.text.size();
    if (*b == '+') ++b;  // from_chars does not take a leading '+'
    const auto [ptr, ec] = std::from_chars(b, e, x);
    if (ec == std::errc::result_out_of_range) {
      // Underflow to a subnormal or zero is harmless; overflow is not.
      if (std::abs(std::strtod(std::string(t.text).c_str(), nullptr)) > 1.0)
        fail(t.line, "the number " + std::string(t.text) + " is too large for double precision");
      x = std::strtod(std::string(t.text).c_str(), nullptr);
    } else if (ec != std::errc() || ptr != e) {
      fail(t.line, "malformed number '" + std::string(t.text) + "'");
    }
    return x;
  }

  /// A probability: an unsigned number in [0, 1].
  double read_probability(const std::string& context, std::size_t expected, std::size_t got) {
    if (!at_number()) {
      if (expected == 1)
        fail_here(context + ": expected a probability, found " + cassandra::describe(tok_));
      fail_here(context + ": expected " + std::to_string(expected) + " probabilities, found " +
                std::to_string(got) + " before " + cassandra::describe(tok_));
    }
    if (tok_.has_sign)
      fail_here(context + ": a probability cannot have a sign ('" + std::string(tok_.text) + "')");
    const double p = parse_double(tok_);
    if (!(p >= 0.0 && p <= 1.0))
      fail_here(context + ": probability " + std::string(tok_.text) + " is outside [0, 1]");
    advance();
    return p;
  }

  /// A reward (or cost): any finite number, signed or not.
  double read_value(const std::string& context, std::size_t expected, std::size_t got) {
    if (!at_number()) {
      if (expected == 1)
        fail_here(context + ": expected a number, found " + cassandra::describe(tok_));
      fail_here(context + ": expected " + std::to_string(expected) + " numbers, found " +
                std::to_string(got) + " before " + cassandra::describe(tok_));
    }
    const double v = parse_double(tok_);
    advance();
    return v;
  }

  /// After a statement's values, the next token must start a statement.
  void expect_statement_end(const std::string& context, std::size_t count) {
    if (at_statement_start()) return;
    if (at_word("discount") || at_word("values") || at_word("states") || at_word("actions") ||
        at_word("observations") || at_word("start"))
      fail_here("'" + std::string(tok_.text) +
                ":' must come before the first T:, O: or R: statement");
    if (at_number())
      fail_here("unexpected number '" + std::string(tok_.text) + "': " + context + " takes " +
                std::to_string(count) + (count == 1 ? " number" : " numbers") +
                ", and this one is extra");
    fail_here("unexpected " + cassandra::describe(tok_) + " after " + context +
              " (expected T:, O: or R:)");
  }

  // ---- preamble -----------------------------------------------------------------------
  void read_dimension(Dimension& d, const char* keyword) {
    if (d.line)
      fail_here(std::string("'") + keyword + ":' is given twice (first at line " +
                std::to_string(d.line) + ")");
    d.line = tok_.line;
    advance();
    expect_colon(std::string("'") + keyword + "'");
    if (tok_.kind == TokenKind::integer) {
      if (tok_.has_sign) fail_here(std::string("the number of ") + d.what + "s cannot be signed");
      unsigned long long n = 0;
      const auto [ptr, ec] =
          std::from_chars(tok_.text.data(), tok_.text.data() + tok_.text.size(), n);
      if (ec != std::errc() || n > opt_.max_states)
        fail_here(std::string("'") + keyword + ": " + std::string(tok_.text) + "' declares more " +
                  d.what + "s than mdplab will read (the limit is " +
                  std::to_string(opt_.max_states) + ")");
      if (n == 0)
        fail_here(std::string("'") + keyword + ": 0': there must be at least one " + d.what);
      d.size = static_cast<int>(n);  // the names "0", "1", ... are made after the memory check
      advance();
    } else {
      while (tok_.kind == TokenKind::name && !is_reserved(tok_.text)) {
        std::string nm(tok_.text);
        if (!d.index.emplace(nm, static_cast<int>(d.names.size())).second)
          fail_here(std::string("the ") + d.what + " name '" + nm + "' is declared twice");
        d.names.push_back(std::move(nm));
        advance();
        if (d.names.size() > opt_.max_states)
          fail_here(std::string("too many ") + d.what + "s (the limit is " +
                    std::to_string(opt_.max_states) + ")");
      }
      if (d.names.empty())
        fail_here(std::string("'") + keyword + ":' needs a count or a list of names, found " +
                  cassandra::describe(tok_));
      d.size = static_cast<int>(d.names.size());
    }
  }

  void read_preamble() {
    for (;;) {
      if (at_word("discount")) {
        if (discount_line_)
          fail_here("'discount:' is given twice (first at line " + std::to_string(discount_line_) +
                    ")");
        discount_line_ = tok_.line;
        advance();
        expect_colon("'discount'");
        if (!at_number())
          fail_here("expected a number after 'discount:', found " + cassandra::describe(tok_));
        discount_ = parse_double(tok_);
        if (!(discount_ >= 0.0 && discount_ <= 1.0))
          fail_here("discount " + std::string(tok_.text) + " is outside [0, 1]");
        advance();
      } else if (at_word("values")) {
        if (values_line_)
          fail_here("'values:' is given twice (first at line " + std::to_string(values_line_) +
                    ")");
        values_line_ = tok_.line;
        advance();
        expect_colon("'values'");
        if (at_word("reward")) {
          sense_ = Sense::reward;
        } else if (at_word("cost")) {
          sense_ = Sense::cost;
        } else if (opt_.lenient && (at_word("rewards") || at_word("costs"))) {
          sense_ = at_word("rewards") ? Sense::reward : Sense::cost;
          warn(tok_.line, "'values: " + std::string(tok_.text) + "' read as 'values: " +
                              (sense_ == Sense::reward ? "reward" : "cost") +
                              "' (pomdp-solve accepts only reward or cost)");
        } else {
          fail_here("'values:' must be 'reward' or 'cost', found " + cassandra::describe(tok_));
        }
        advance();
      } else if (at_word("states")) {
        read_dimension(states_, "states");
      } else if (at_word("actions")) {
        read_dimension(actions_, "actions");
      } else if (at_word("observations")) {
        read_dimension(observations_, "observations");
      } else {
        break;
      }
    }
    if (!states_.line)
      fail_here("the file has no 'states:' line before " + cassandra::describe(tok_));
    if (!actions_.line)
      fail_here("the file has no 'actions:' line before " + cassandra::describe(tok_));
    if (!values_line_)
      warn(0,
           "the file has no 'values:' line; its numbers are read as rewards (pomdp-solve "
           "requires the line)");
    pomdp_ = observations_.line != 0;
    // Refuse before allocating: each state-action row costs its bookkeeping even when empty,
    // and a POMDP's observation model is dense.
    const double rows = static_cast<double>(states_.size) * actions_.size;
    fixed_bytes_ =
        rows * kBytesPerRow +
        (static_cast<double>(states_.size) + actions_.size + observations_.size) * kBytesPerName;
    if (pomdp_) fixed_bytes_ += rows * observations_.size * sizeof(double);
    if (fixed_bytes_ > static_cast<double>(opt_.max_memory_bytes))
      fail(pomdp_ ? observations_.line : actions_.line,
           std::to_string(states_.size) + " states x " + std::to_string(actions_.size) +
               " actions" +
               (pomdp_ ? " x " + std::to_string(observations_.size) + " observations" : "") +
               " would need " + bytes_text(fixed_bytes_) +
               ", more than the memory limit max_memory_bytes of " +
               bytes_text(static_cast<double>(opt_.max_memory_bytes)),
           {OptionField::max_memory_bytes});
    for (Dimension* d : {&states_, &actions_, &observations_})
      if (d->names.empty() && d->size > 0) {
        d->names.reserve(static_cast<std::size_t>(d->size));
        for (int i = 0; i < d->size; ++i) d->names.push_back(std::to_string(i));
      }
  }

  static std::string bytes_text(double b) {
    const char* unit[] = {"bytes", "KiB", "MiB", "GiB", "TiB", "PiB"};
    int i = 0;
    while (b >= 1024.0 && i < 5) b /= 1024.0, ++i;
    return fmt_g(b, 3) + " " + unit[i];
  }

  /// Called before a statement adds `extra` transitions: refuses what would exceed the limit.
  void reserve_nonzeros(double extra, std::size_t line) {
    const double need = fixed_bytes_ + (static_cast<double>(nonzeros_) + extra) * kBytesPerNonzero;
    if (need > static_cast<double>(opt_.max_memory_bytes))
      fail(line,
           "the transitions would need " + bytes_text(need) +
               ", more than the memory limit max_memory_bytes of " +
               bytes_text(static_cast<double>(opt_.max_memory_bytes)),
           {OptionField::max_memory_bytes});
  }

  // ---- indices ------------------------------------------------------------------------
  /// A state, action or observation given by index or name; `*` is kWildcard.
  int read_index(const Dimension& d, bool allow_wildcard = true) {
    if (tok_.kind == TokenKind::star) {
      if (!allow_wildcard)
        fail_here(std::string("a wildcard '*' is not allowed here for the ") + d.what);
      advance();
      return kWildcard;
    }
    if (tok_.kind == TokenKind::integer && !tok_.has_sign) {
      long long i = -1;
      std::from_chars(tok_.text.data(), tok_.text.data() + tok_.text.size(), i);
      if (i < 0 || i >= d.size)
        fail_here(std::string(d.what) + " index " + std::string(tok_.text) +
                  " is out of range (the file declares " + std::to_string(d.size) + " " + d.what +
                  "s, numbered 0 to " + std::to_string(d.size - 1) + ")");
      advance();
      return static_cast<int>(i);
    }
    if (tok_.kind == TokenKind::name) {
      auto it = d.index.find(std::string(tok_.text));
      if (it == d.index.end()) {
        if (d.index.empty())
          fail_here("unknown " + std::string(d.what) + " '" + std::string(tok_.text) + "' (the " +
                    d.what + "s are numbered 0 to " + std::to_string(d.size - 1) + ")");
        fail_here("unknown " + std::string(d.what) + " '" + std::string(tok_.text) + "'");
      }
      advance();
      return it->second;
    }
    fail_here(std::string("expected a ") + d.what + " (a name, an index or *), found " +
              cassandra::describe(tok_));
  }

  std::vector<int> range(int i, const Dimension& d) const {
    std::vector<int> out;
    if (i == kWildcard) {
      out.resize(d.size);
      for (int k = 0; k < d.size; ++k) out[k] = k;
    } else {
      out.push_back(i);
    }
    return out;
  }

  // ---- start --------------------------------------------------------------------------
  // A start distribution is accepted in an MDP file too (pomdp-solve takes only `start: STATE`
  // there); docs/cassandra-format.md lists this leniency.
  void read_start() {
    const std::size_t line = tok_.line;
    start_line_ = line;
    advance();
    const int S = states_.size;
    if (at_word("include") || at_word("exclude")) {
      const bool include = at_word("include");
      advance();
      expect_colon(include ? "'start include'" : "'start exclude'");
      std::vector<char> listed(S, 0);
      int count = 0;
      while (tok_.kind == TokenKind::integer ||
             (tok_.kind == TokenKind::name && !is_reserved(tok_.text))) {
        const int s = read_index(states_, false);
        if (!listed[s]) ++count;
        listed[s] = 1;
      }
      if (count == 0) fail_here("'start include/exclude:' needs a list of states");
      const int chosen = include ? count : S - count;
      if (chosen == 0) fail(line, "'start exclude:' excludes every state");
      start_.assign(S, 0.0);
      for (int s = 0; s < S; ++s)
        if (static_cast<bool>(listed[s]) == include) start_[s] = 1.0 / chosen;
      return;
    }
    expect_colon("'start'");
    if (at_word("uniform")) {
      advance();
      start_.assign(S, 1.0 / S);
      return;
    }
    if (tok_.kind == TokenKind::name) {
      const int s = read_index(states_, false);
      start_.assign(S, 0.0);
      start_[s] = 1.0;
      return;
    }
    if (tok_.kind == TokenKind::integer && S > 1) {
      // `start: 3` names a state; a distribution has S numbers. Look at the first one only:
      // a distribution of S > 1 entries whose first entry is an integer other than 0 or 1 is
      // impossible, and "1 0 0" or "0 1 0" are distributions.
      const std::string_view text = tok_.text;
      if (text != "0" && text != "1") {
        const int s = read_index(states_, false);
        start_.assign(S, 0.0);
        start_[s] = 1.0;
        return;
      }
    }
    if (!at_number())
      fail_here("expected a state or " + std::to_string(S) +
                " probabilities after 'start:', found " + cassandra::describe(tok_));
    const Token first = tok_;
    start_.resize(S);
    start_[0] = read_probability("'start:'", S, 0);
    if (S > 1 && !at_number() && first.kind == TokenKind::integer) {
      // A single integer: `start: 0` or `start: 1` names a state.
      start_.assign(S, 0.0);
      start_[first.text == "1" ? 1 : 0] = 1.0;
      return;
    }
    for (int s = 1; s < S; ++s) start_[s] = read_probability("'start:'", S, s);
    double sum = 0.0;
    for (double p : start_) sum += p;
    if (std::abs(sum - 1.0) > opt_.row_sum_tolerance)
      fail(line, "the start distribution sums to " + fmt_g(sum, 10) + ", not 1");
    if (std::abs(sum - 1.0) > kExactSum) {
      for (double& p : start_) p /= sum;
      warn(line, "the start distribution sums to " + fmt_g(sum, 10) + "; it was renormalised");
    }
  }

  // ---- T: -----------------------------------------------------------------------------
  using Row = std::vector<std::pair<int, double>>;  // (next state, probability), sorted

  Row& t_row(int a, int s) { return T_[static_cast<std::size_t>(a) * states_.size + s]; }

  void set_t_entry(int a, int s, int next, double p, std::size_t line) {
    Row& row = t_row(a, s);
    auto it = std::lower_bound(row.begin(), row.end(), next,
                               [](const auto& e, int v) { return e.first < v; });
    if (it != row.end() && it->first == next) {
      if (p == 0.0)
        row.erase(it);
      else
        it->second = p;
    } else if (p != 0.0) {
      row.insert(it, {next, p});
    }
    T_line_[static_cast<std::size_t>(a) * states_.size + s] = line;
  }

  void set_t_row(int a, int s, const Row& row, std::size_t line) {
    Row& old = t_row(a, s);
    if (row.size() > old.size())
      reserve_nonzeros(static_cast<double>(row.size() - old.size()), line);
    nonzeros_ = nonzeros_ - old.size() + row.size();
    old = row;
    T_line_[static_cast<std::size_t>(a) * states_.size + s] = line;
  }

  Row read_prob_row(const std::string& context, std::size_t expected, std::size_t already) {
    Row row;
    const int S = states_.size;
    for (int t = 0; t < S; ++t) {
      const double p = read_probability(context, expected, already + t);
      if (p != 0.0) row.emplace_back(t, p);
    }
    return row;
  }

  void read_t() {
    const std::size_t line = tok_.line;
    advance();
    expect_colon("'T'");
    const int S = states_.size;
    const int a = read_index(actions_);
    std::string ctx = "'T: " + label(actions_, a);
    if (tok_.kind != TokenKind::colon) {
      ctx += "'";
      // T: a  followed by a matrix, `uniform` or `identity`.
      if (at_word("uniform") || at_word("identity")) {
        const bool identity = at_word("identity");
        if (!identity)
          reserve_nonzeros(static_cast<double>(S) * S * (a == kWildcard ? actions_.size : 1), line);
        advance();
        for (int ai : range(a, actions_))
          for (int s = 0; s < S; ++s) {
            Row row;
            if (identity)
              row.emplace_back(s, 1.0);
            else
              for (int t = 0; t < S; ++t) row.emplace_back(t, 1.0 / S);
            set_t_row(ai, s, row, line);
          }
      } else {
        const std::size_t expected = static_cast<std::size_t>(S) * S;
        std::vector<Row> rows(S);
        for (int s = 0; s < S; ++s)
          rows[s] = read_prob_row(ctx, expected, static_cast<std::size_t>(s) * S);
        for (int ai : range(a, actions_))
          for (int s = 0; s < S; ++s) set_t_row(ai, s, rows[s], line);
        expect_statement_end(
            ctx + " (a " + std::to_string(S) + " x " + std::to_string(S) + " matrix)", expected);
        return;
      }
      expect_statement_end(ctx, 0);
      return;
    }
    advance();
    const int s = read_index(states_);
    ctx += " : " + label(states_, s);
    if (tok_.kind != TokenKind::colon) {
      ctx += "'";
      // T: a : s  followed by a row, `uniform` or `reset`.
      Row row;
      if (at_word("uniform")) {
        advance();
        for (int t = 0; t < S; ++t) row.emplace_back(t, 1.0 / S);
      } else if (at_word("reset")) {
        if (start_.empty())
          fail_here(
              "'reset' sends the process to the start state, but the file has no "
              "'start:' line");
        advance();
        // The row becomes the start distribution (pomdp-solve does this for a POMDP; for an
        // MDP it sets only T(a, s, start) = 1, which differs only where it would be an error).
        for (int t = 0; t < S; ++t)
          if (start_[t] != 0.0) row.emplace_back(t, start_[t]);
      } else if (at_word("identity")) {
        fail_here(
            "'identity' is only valid for a whole matrix ('T: a identity'), not for one "
            "row");
      } else {
        row = read_prob_row(ctx, S, 0);
        for (int ai : range(a, actions_))
          for (int si : range(s, states_)) set_t_row(ai, si, row, line);
        expect_statement_end(ctx, S);
        return;
      }
      for (int ai : range(a, actions_))
        for (int si : range(s, states_)) set_t_row(ai, si, row, line);
      expect_statement_end(ctx, 0);
      return;
    }
    advance();
    const int next = read_index(states_);
    ctx += " : " + label(states_, next) + "'";
    const double p = read_probability(ctx, 1, 0);
    for (int ai : range(a, actions_))
      for (int si : range(s, states_))
        for (int ti : range(next, states_)) set_t_entry(ai, si, ti, p, line);
    expect_statement_end(ctx, 1);
  }

  // ---- O: -----------------------------------------------------------------------------
  void read_o() {
    const std::size_t line = tok_.line;
    if (!pomdp_)
      fail_here(
          "an 'O:' statement in a file without 'observations:' (an MDP has no "
          "observation model)");
    advance();
    expect_colon("'O'");
    const int S = states_.size, Z = observations_.size;
    const int a = read_index(actions_);
    std::string ctx = "'O: " + label(actions_, a);
    auto set_row = [&](int ai, int s, const std::vector<double>& row) {
      std::copy(row.begin(), row.end(), obs_.begin() + obs_offset(ai, s));
      O_line_[static_cast<std::size_t>(ai) * S + s] = line;
    };
    auto read_row = [&](std::size_t expected, std::size_t already) {
      std::vector<double> row(Z);
      for (int o = 0; o < Z; ++o) row[o] = read_probability(ctx, expected, already + o);
      return row;
    };
    if (tok_.kind != TokenKind::colon) {
      ctx += "'";
      if (at_word("uniform")) {
        advance();
        const std::vector<double> row(Z, 1.0 / Z);
        for (int ai : range(a, actions_))
          for (int s = 0; s < S; ++s) set_row(ai, s, row);
        expect_statement_end(ctx, 0);
        return;
      }
      if (at_word("identity")) fail_here("'identity' is not valid for an observation matrix");
      const std::size_t expected = static_cast<std::size_t>(S) * Z;
      std::vector<std::vector<double>> rows(S);
      for (int s = 0; s < S; ++s) rows[s] = read_row(expected, static_cast<std::size_t>(s) * Z);
      for (int ai : range(a, actions_))
        for (int s = 0; s < S; ++s) set_row(ai, s, rows[s]);
      expect_statement_end(ctx, expected);
      return;
    }
    advance();
    const int s = read_index(states_);
    ctx += " : " + label(states_, s);
    if (tok_.kind != TokenKind::colon) {
      ctx += "'";
      std::vector<double> row;
      if (at_word("uniform")) {
        advance();
        row.assign(Z, 1.0 / Z);
      } else {
        row = read_row(Z, 0);
      }
      for (int ai : range(a, actions_))
        for (int si : range(s, states_)) set_row(ai, si, row);
      expect_statement_end(ctx, row.empty() ? 0 : Z);
      return;
    }
    advance();
    const int o = read_index(observations_);
    ctx += " : " + label(observations_, o) + "'";
    const double p = read_probability(ctx, 1, 0);
    for (int ai : range(a, actions_))
      for (int si : range(s, states_))
        for (int oi : range(o, observations_)) {
          obs_[obs_offset(ai, si) + oi] = p;
          O_line_[static_cast<std::size_t>(ai) * S + si] = line;
        }
    expect_statement_end(ctx, 1);
  }

  std::size_t obs_offset(int a, int s) const {
    return (static_cast<std::size_t>(a) * states_.size + s) * observations_.size;
  }

  // ---- R: -----------------------------------------------------------------------------
  void read_r() {
    RewardStatement st;
    st.line = tok_.line;
    advance();
    expect_colon("'R'");
    st.a = read_index(actions_);
    std::string ctx = "'R: " + label(actions_, st.a);
    if (tok_.kind == TokenKind::colon) {
      advance();
      st.s = read_index(states_);
      ctx += " : " + label(states_, st.s);
      st.parts = 2;
      if (tok_.kind == TokenKind::colon) {
        advance();
        st.next = read_index(states_);
        ctx += " : " + label(states_, st.next);
        st.parts = 3;
        if (tok_.kind == TokenKind::colon) {
          advance();
          st.obs = read_index(pomdp_ ? observations_ : no_observations_);
          ctx += " : *";
          st.parts = 4;
        }
      }
    }
    ctx += "'";
    const std::size_t S = states_.size, Z = observations_.size;
    std::size_t count = 0;
    if (pomdp_) {
      switch (st.parts) {
        case 1:
          fail(st.line, ctx +
                            ": in a POMDP file a reward needs at least an action and a state "
                            "('R: a : s' followed by a " +
                            std::to_string(S) + " x " + std::to_string(Z) + " matrix)");
        case 2:
          count = S * Z;
          break;
        case 3:
          count = Z;
          break;
        default:
          count = 1;
          break;
      }
    } else {
      switch (st.parts) {
        case 1:
          count = S * S;
          break;
        case 2:
          count = S;
          break;
        default:
          count = 1;
          break;
      }
      if (st.parts == 4 && !warned_four_part_) {
        warned_four_part_ = true;
        warn(st.line,
             "4-part 'R: a : s : s' : *' lines are accepted in an MDP file (pomdp-solve "
             "accepts only 'R: a : s : s' v' there)");
      }
    }
    st.values.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      st.values[i] = read_value(ctx, count, i);
      if (!std::isfinite(st.values[i])) fail(st.line, ctx + ": the reward is not finite");
    }
    expect_statement_end(ctx, count);
    rewards_.push_back(std::move(st));
  }

  std::string label(const Dimension& d, int i) const {
    return i == kWildcard ? "*" : d.names[static_cast<std::size_t>(i)];
  }

  void warn(std::size_t line, const std::string& message) {
    warnings_.push_back(line ? file_ + ":" + std::to_string(line) + ": " + message
                             : file_ + ": " + message);
  }

  // ---- assembly -----------------------------------------------------------------------
  bool unavailable_row(int a, int s) const {
    return terminal_[s] || unavailable_[static_cast<std::size_t>(a) * states_.size + s];
  }
  void check_rows();
  void apply_pragmas();
  int pragma_index(const Dimension& d, const std::string& word, std::size_t line) const;
  CassandraModel assemble();

  static constexpr double kExactSum = 1e-12;

  Lexer lex_;
  std::string file_;
  CassandraReadOptions opt_;
  Token tok_;
  Dimension states_, actions_, observations_;
  // In an MDP the observation of a 4-part R: must be '*': an empty dimension accepts only that.
  Dimension no_observations_{"observation (an MDP file has none: write '*')", 0, {}, {}, 0};
  bool pomdp_ = false;
  double discount_ = 0.0;
  std::size_t discount_line_ = 0, values_line_ = 0, start_line_ = 0;
  Sense sense_ = Sense::reward;
  std::vector<double> start_;
  std::vector<Row> T_;
  std::vector<std::size_t> T_line_;
  std::vector<double> obs_;
  std::vector<std::size_t> O_line_;
  std::vector<RewardStatement> rewards_;
  bool warned_four_part_ = false;
  std::vector<std::string> warnings_;
  // Memory accounting for --max-memory: per row (vector header, line, later row offsets and
  // action) and per transition (while reading, and in the model: index, probability, reward).
  static constexpr double kBytesPerRow = sizeof(std::vector<int>) + 3 * sizeof(std::size_t) + 4;
  static constexpr double kBytesPerName = 2 * sizeof(std::string);  // in the reader and the model
  static constexpr double kBytesPerNonzero = 2 * (sizeof(int) + sizeof(double)) + sizeof(double);
  double fixed_bytes_ = 0.0;
  std::size_t nonzeros_ = 0;
  std::vector<char> terminal_;     // per state: `#! mdplab terminal`
  std::vector<char> unavailable_;  // per (a, s): `#! mdplab unavailable`
};

void Reader::check_rows() {
  const int S = states_.size, A = actions_.size;
  // Transition rows: every (a, s) must be given and sum to 1 within the tolerance; rows that are
  // off by more than rounding but within the tolerance are renormalised, and the user is told.
  std::size_t renormalised = 0, first_line = 0;
  double worst = 0.0;
  std::string first_where;
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s) {
      Row& row = t_row(a, s);
      const std::size_t line = T_line_[static_cast<std::size_t>(a) * S + s];
      const std::string where =
          "action '" + actions_.names[a] + "', state '" + states_.names[s] + "'";
      if (unavailable_row(a, s)) continue;
      if (row.empty()) {
        if (line) fail(line, where + ": every transition probability is 0 (a row must sum to 1)");
        fail(0, where + ": no T: statement gives its transition probabilities");
      }
      double sum = 0.0;
      for (const auto& e : row) sum += e.second;
      const double dev = std::abs(sum - 1.0);
      if (dev > opt_.row_sum_tolerance)
        fail(line, where + ": transition probabilities sum to " + fmt_g(sum, 10) +
                       ", not 1 (tolerance " + fmt_g(opt_.row_sum_tolerance, 3) + ")");
      if (dev > kExactSum) {
        for (auto& e : row) e.second /= sum;
        if (renormalised++ == 0) first_line = line, first_where = where;
        worst = std::max(worst, dev);
      }
    }
  if (renormalised)
    warn(first_line, std::to_string(renormalised) + " transition row" +
                         (renormalised == 1 ? "" : "s") + " sum to 1 only within " +
                         fmt_g(worst, 3) + " (first: " + first_where +
                         "); they were renormalised (a row_sum_tolerance of 1e-12 refuses them)");

  if (!pomdp_) return;
  const int Z = observations_.size;
  std::size_t o_renormalised = 0, o_first_line = 0;
  double o_worst = 0.0;
  for (int a = 0; a < A; ++a)
    for (int s = 0; s < S; ++s) {
      const std::size_t line = O_line_[static_cast<std::size_t>(a) * S + s];
      const std::string where =
          "action '" + actions_.names[a] + "', state '" + states_.names[s] + "'";
      double* row = obs_.data() + obs_offset(a, s);
      double sum = 0.0;
      for (int o = 0; o < Z; ++o) sum += row[o];
      if (!line) fail(0, where + ": no O: statement gives its observation probabilities");
      const double dev = std::abs(sum - 1.0);
      if (dev > opt_.row_sum_tolerance)
        fail(line, where + ": observation probabilities sum to " + fmt_g(sum, 10) +
                       ", not 1 (tolerance " + fmt_g(opt_.row_sum_tolerance, 3) + ")");
      if (dev > kExactSum) {
        for (int o = 0; o < Z; ++o) row[o] /= sum;
        if (o_renormalised++ == 0) o_first_line = line;
        o_worst = std::max(o_worst, dev);
      }
    }
  if (o_renormalised)
    warn(o_first_line, std::to_string(o_renormalised) + " observation row" +
                           (o_renormalised == 1 ? "" : "s") + " sum to 1 only within " +
                           fmt_g(o_worst, 3) + "; they were renormalised");
}

int Reader::pragma_index(const Dimension& d, const std::string& word, std::size_t line) const {
  if (auto it = d.index.find(word); it != d.index.end()) return it->second;
  if (d.index.empty() && !word.empty() &&
      std::all_of(word.begin(), word.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    const long long i = std::stoll(word);
    if (i < d.size) return static_cast<int>(i);
  }
  fail(line, "'#! mdplab' names unknown " + std::string(d.what) + " '" + word + "'");
}

void Reader::apply_pragmas() {
  const int S = states_.size, A = actions_.size;
  terminal_.assign(S, 0);
  unavailable_.assign(static_cast<std::size_t>(A) * S, 0);
  for (const auto& p : lex_.pragmas()) {
    if (p.words.empty()) continue;
    if (p.words[0] == "terminal" && p.words.size() == 2) {
      // Written by mdplab for a terminal state: every action is a self-loop with reward 0
      // (so other readers get the same values), and mdplab reads the state back as terminal.
      const int s = pragma_index(states_, p.words[1], p.line);
      for (int a = 0; a < A; ++a) {
        const Row& row = t_row(a, s);
        if (!(row.size() == 1 && row[0].first == s && row[0].second == 1.0))
          fail(p.line, "state '" + states_.names[s] + "' is marked terminal, but action '" +
                           actions_.names[a] + "' does not keep it in place with probability 1");
      }
      terminal_[s] = 1;
    } else if (p.words[0] == "unavailable" && p.words.size() == 3) {
      // Written by mdplab for an action a state does not have (as a copy of an available one,
      // so other readers get the same optimal values).
      const int s = pragma_index(states_, p.words[1], p.line);
      const int a = pragma_index(actions_, p.words[2], p.line);
      unavailable_[static_cast<std::size_t>(a) * S + s] = 1;
    } else {
      warn(p.line, "unknown '#! mdplab' comment ignored");
    }
  }
  for (int s = 0; s < S; ++s) {
    if (terminal_[s]) continue;
    bool any = false;
    for (int a = 0; a < A && !any; ++a) any = !unavailable_[static_cast<std::size_t>(a) * S + s];
    if (!any)
      fail(0, "every action of state '" + states_.names[s] +
                  "' is marked unavailable (mark it '#! mdplab terminal' instead)");
  }
}

CassandraModel Reader::assemble() {
  const int S = states_.size, A = actions_.size, Z = observations_.size;
  apply_pragmas();
  check_rows();

  MdpData d;
  d.state_names = states_.names;
  d.action_names = actions_.names;
  d.state_rows.reserve(static_cast<std::size_t>(S) + 1);
  d.state_rows.push_back(0);
  d.row_nonzeros.push_back(0);
  std::vector<RowIndex> row_of(static_cast<std::size_t>(A) * S, -1);
  for (int s = 0; s < S; ++s) {
    for (int a = 0; a < A; ++a) {
      if (unavailable_row(a, s)) continue;
      row_of[static_cast<std::size_t>(a) * S + s] = static_cast<RowIndex>(d.row_action.size());
      d.row_action.push_back(a);
      for (const auto& [t, p] : t_row(a, s)) {
        d.next_state.push_back(t);
        d.probability.push_back(p);
      }
      d.row_nonzeros.push_back(static_cast<NonzeroIndex>(d.next_state.size()));
    }
    d.state_rows.push_back(static_cast<RowIndex>(d.row_action.size()));
  }
  T_.clear();
  T_.shrink_to_fit();

  // Rewards: apply the R: statements in order (the last one that covers an entry wins), but
  // only where a transition exists: R(a, s, s') matters only when T(a, s, s') > 0.
  const std::size_t per = pomdp_ ? static_cast<std::size_t>(Z) : 1;
  std::vector<double> r(d.next_state.size() * per, 0.0);
  for (const RewardStatement& st : rewards_) {
    for (int a : range(st.a, actions_))
      for (int s : range(st.s, states_)) {
        const RowIndex k = row_of[static_cast<std::size_t>(a) * S + s];
        if (k < 0) continue;
        NonzeroIndex b = d.row_nonzeros[k], e = d.row_nonzeros[k + 1];
        if (st.next != kWildcard) {
          auto it = std::lower_bound(d.next_state.begin() + b, d.next_state.begin() + e, st.next);
          if (it == d.next_state.begin() + e || *it != st.next) continue;
          b = it - d.next_state.begin();
          e = b + 1;
        }
        for (NonzeroIndex j = b; j < e; ++j) {
          const auto t = static_cast<std::size_t>(d.next_state[j]);
          if (!pomdp_) {
            r[j] = st.parts == 1   ? st.values[static_cast<std::size_t>(s) * S + t]
                   : st.parts == 2 ? st.values[t]
                                   : st.values[0];
            continue;
          }
          for (int o : range(st.obs, observations_)) {
            const auto oi = static_cast<std::size_t>(o);
            r[j * per + oi] = st.parts == 2   ? st.values[t * per + oi]
                              : st.parts == 3 ? st.values[oi]
                                              : st.values[0];
          }
        }
      }
  }
  rewards_.clear();
  if (pomdp_) {
    // The fully observable MDP of a POMDP: r(s, a, s') = Σ_o O(a, s', o) R(a, s, s', o)
    // (pomdp-solve computeRewards).
    std::vector<double> folded(d.next_state.size(), 0.0);
    for (RowIndex k = 0; k < static_cast<RowIndex>(d.row_action.size()); ++k) {
      const int a = d.row_action[k];
      for (NonzeroIndex j = d.row_nonzeros[k]; j < d.row_nonzeros[k + 1]; ++j) {
        const double* o = obs_.data() + obs_offset(a, d.next_state[j]);
        double acc = 0.0;
        for (std::size_t z = 0; z < per; ++z) acc += o[z] * r[j * per + z];
        folded[j] = acc;
      }
    }
    r = std::move(folded);
  }
  if (sense_ == Sense::cost)
    for (double& x : r) x = -x;  // costs are minimised: store the negated cost
  d.reward = std::move(r);
  d.sense = sense_;

  if (opt_.discount) {
    if (discount_line_ && *opt_.discount != discount_)
      warn(discount_line_, "the file's discount " + fmt_g(discount_, 10) +
                               " is overridden by the given discount " + fmt_g(*opt_.discount, 10));
    d.discount = *opt_.discount;
  } else if (!discount_line_) {
    fail(0,
         "the file has no 'discount:' line, so it cannot be solved: add one (pomdp-solve "
         "requires it), or give the discount option",
         {OptionField::discount});
  } else {
    d.discount = discount_;
  }
  if (d.discount == 0.0)
    fail(discount_line_, "discount 0 is not supported: mdplab needs a discount in (0, 1]");

  if (!start_.empty())
    d.start = start_;
  else if (pomdp_)
    d.start.assign(static_cast<std::size_t>(S), 1.0 / S);  // pomdp-solve's default
  d.name = file_;

  try {
    return CassandraModel{Mdp(std::move(d)), pomdp_, pomdp_ ? Z : 0, std::move(warnings_)};
  } catch (const ModelError& e) {
    fail(0, e.what());
  }
}

CassandraModel Reader::read() {
  read_preamble();
  const int S = states_.size, A = actions_.size;
  if (at_word("start")) read_start();
  T_.assign(static_cast<std::size_t>(A) * S, {});
  T_line_.assign(static_cast<std::size_t>(A) * S, 0);
  if (pomdp_) {
    obs_.assign(static_cast<std::size_t>(A) * S * observations_.size, 0.0);
    O_line_.assign(static_cast<std::size_t>(A) * S, 0);
  }
  for (;;) {
    if (tok_.kind == TokenKind::end) break;
    if (at_word("T"))
      read_t();
    else if (at_word("O"))
      read_o();
    else if (at_word("R"))
      read_r();
    else if (at_word("discount") || at_word("values") || at_word("states") || at_word("actions") ||
             at_word("observations") || at_word("start"))
      fail_here("'" + std::string(tok_.text) +
                ":' must come before the first T:, O: or R: "
                "statement");
    else
      fail_here("expected T:, O: or R:, found " + cassandra::describe(tok_));
  }
  return assemble();
}

}  // namespace

CassandraModel read_cassandra(std::istream& in, const std::string& name,
                              const CassandraReadOptions& options) {
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = std::move(ss).str();
  Reader reader(text, name, options);
  return reader.read();
}

CassandraModel read_cassandra_file(const std::string& path, const CassandraReadOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open the file");
  return read_cassandra(in, path, options);
}

}  // namespace mdp

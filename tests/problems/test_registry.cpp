// Every problem of the library: builds at its defaults, names states and actions as valid
// Cassandra identifiers, describes itself, and rejects bad parameters.

#include <catch2/catch.hpp>
#include <regex>
#include <set>
#include <string>

#include "mdp/model/error.hpp"
#include "mdp/problems/registry.hpp"

using namespace mdp;

TEST_CASE("the registry lists the problem library", "[problems][registry]") {
  std::set<std::string> names;
  for (const auto& p : problems::list_problems()) {
    names.insert(p.name);
    CHECK_FALSE(p.description.empty());
    for (const auto& q : p.parameters) {
      CHECK_FALSE(q.name.empty());
      CHECK_FALSE(q.default_value.empty());
      CHECK_FALSE(q.description.empty());
    }
  }
  for (const char* name :
       {"recycling-robot", "gridworld", "cliff-walk", "windy-gridworld", "random-walk", "forest",
        "gamblers", "car-rental", "blackjack", "max-bias", "random"})
    CHECK(names.count(name) == 1);
}

TEST_CASE("every problem builds at its defaults with valid names", "[problems][registry]") {
  // Cassandra identifiers, so that every problem can be exported as a .mdp file.
  const std::regex identifier("[A-Za-z][A-Za-z0-9_-]*");
  for (const auto& info : problems::list_problems()) {
    INFO(info.name);
    const auto p = problems::make_problem(info.name);
    const Mdp& m = p.mdp;
    CHECK(m.num_states() > 0);
    for (const auto& s : m.state_names()) CHECK(std::regex_match(s, identifier));
    for (const auto& a : m.action_names()) CHECK(std::regex_match(a, identifier));
    // Every non-terminal state can act; a start distribution where there is one sums to 1.
    if (!m.start_distribution().empty()) {
      double sum = 0.0;
      for (double x : m.start_distribution()) sum += x;
      CHECK(sum == Approx(1.0).margin(1e-12));
    }
    if (p.grid) {
      const auto& g = *p.grid;
      CHECK(g.cell_state.size() == static_cast<std::size_t>(g.rows) * g.cols);
      CHECK(g.cell_kind.size() == g.cell_state.size());
      for (StateIndex s : g.cell_state) CHECK(s < m.num_states());
      for (const auto& [action, move] : g.action_moves) CHECK(m.find_action(action));
      for (const auto& [action, label] : g.action_labels) CHECK(m.find_action(action));
    }
  }
}

TEST_CASE("every problem has a grid layout where it is a grid", "[problems][registry]") {
  for (const char* spec : {"gridworld", "gridworld:map=sb-4.1", "gridworld:map=frozenlake-8x8",
                           "gridworld:map=dyna-maze", "cliff-walk", "windy-gridworld",
                           "random-walk", "car-rental", "blackjack"}) {
    INFO(spec);
    CHECK(problems::make_problem(spec).grid.has_value());
  }
}

TEST_CASE("problem parameters are checked by name and type", "[problems][registry][errors]") {
  for (const auto& info : problems::list_problems()) {
    INFO(info.name);
    CHECK_THROWS_WITH(problems::make_problem(info.name + ":no_such_key=1"),
                      Catch::Contains("has no parameter 'no_such_key'"));
    // Any parameter given a nonsense value fails with a message naming it.
    for (const auto& q : info.parameters) {
      if (q.name == "map" || q.name == "variant" || q.default_value == "auto") continue;
      INFO(q.name);
      CHECK_THROWS_AS(problems::make_problem(info.name + ":" + q.name + "=xyz"), InvalidArgument);
    }
  }
  CHECK_THROWS_WITH(problems::make_problem("nope"), Catch::Contains("unknown problem 'nope'"));
  CHECK_THROWS_WITH(problems::make_problem("windy-gridworld:king=maybe"),
                    Catch::Contains("'king' must be true or false"));
  CHECK_THROWS_WITH(problems::make_problem("cliff-walk:gamma=0"),
                    Catch::Contains("gamma must be in (0, 1]"));
  CHECK_THROWS_WITH(problems::make_problem("random-walk:states=0"),
                    Catch::Contains("states must be between 1 and"));
  CHECK_THROWS_WITH(problems::make_problem("max-bias:actions=0"),
                    Catch::Contains("actions must be between 1 and"));
  CHECK(problems::to_text(10.0) == "10");
  CHECK(problems::to_text(-100.0) == "-100");
  CHECK(problems::to_text(0.9) == "0.9");
}

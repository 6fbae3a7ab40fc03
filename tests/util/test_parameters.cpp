// Declared parameters: one mechanism refuses unknown keys and bad values for learners and
// problems alike.

#include <catch2/catch.hpp>

#include "mdp/model/error.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/util/parameters.hpp"

TEST_CASE("a parameter set reads declared values and defaults", "[util][parameters]") {
  const std::vector<mdp::ParameterSpec> specs{
      {"name", "x", "a text"},
      mdp::real_parameter("rate", "0.5", "a rate", 0.0, 1.0),
      mdp::integer_parameter("count", "3", "a count", 1),
      mdp::choice_parameter("mode", "fast", "a mode", {"fast", "slow"}),
      {"flag", "false", "a flag", mdp::ParameterType::boolean}};
  const mdp::ParameterSet p("widget 'w'", specs, {{"rate", "0.25"}, {"mode", "slow"}});
  CHECK(p.text("name") == "x");
  CHECK(p.real("rate") == 0.25);
  CHECK(p.integer("count") == 3);
  CHECK(p.text("mode") == "slow");
  CHECK_FALSE(p.boolean("flag"));
  CHECK(p.given("rate"));
  CHECK_FALSE(p.given("count"));
  CHECK_THROWS_WITH(p.real("nope"), Catch::Contains("reads undeclared parameter 'nope'"));
}

TEST_CASE("a parameter set refuses unknown keys and bad values, naming them",
          "[util][parameters]") {
  const std::vector<mdp::ParameterSpec> specs{
      mdp::real_parameter("rate", "0.5", "a rate", 0.0, 1.0),
      mdp::integer_parameter("count", "3", "a count", 1),
      mdp::choice_parameter("mode", "fast", "a mode", {"fast", "slow"})};
  auto make = [&](mdp::ParameterValues v) { return mdp::ParameterSet("widget 'w'", specs, v); };
  CHECK_THROWS_WITH(make({{"speed", "2"}}),
                    "widget 'w' has no parameter 'speed' (parameters: rate, count, mode)");
  CHECK_THROWS_WITH(make({{"rate", "fast"}}), Catch::Contains("'rate' must be a number"));
  CHECK_THROWS_WITH(make({{"rate", "2"}}), Catch::Contains("'rate' must be in [0, 1]"));
  CHECK_THROWS_WITH(make({{"count", "0"}}), Catch::Contains("'count' must be at least 1"));
  CHECK_THROWS_WITH(make({{"count", "1.5"}}), Catch::Contains("'count' must be an integer"));
  CHECK_THROWS_WITH(make({{"mode", "medium"}}), Catch::Contains("must be one of fast, slow"));
  const std::vector<mdp::ParameterSpec> none;
  CHECK_THROWS_WITH(mdp::ParameterSet("widget 'v'", none, {{"a", "1"}}),
                    "widget 'v' has no parameter 'a' (it takes none)");
}

TEST_CASE("key=value lists are parsed once for everyone", "[util][parameters]") {
  const auto v = mdp::parse_parameter_list("problem 'p'", " a = 1 ,b=x");
  CHECK(v.at("a") == "1");
  CHECK(v.at("b") == "x");
  CHECK_THROWS_WITH(mdp::parse_parameter_list("problem 'p'", "a=1,a=2"),
                    Catch::Contains("'a' is given twice"));
  CHECK_THROWS_WITH(mdp::parse_parameter_list("problem 'p'", "a"),
                    Catch::Contains("expected key=value"));
}

TEST_CASE("problems refuse unknown keys through the same mechanism", "[util][parameters]") {
  CHECK_THROWS_WITH(mdp::problems::make_problem("cliff-walk:lambda=0.5"),
                    Catch::StartsWith("problem 'cliff-walk' has no parameter 'lambda'"));
  CHECK_THROWS_WITH(mdp::problems::make_problem("cliff-walk:gamma=x"),
                    Catch::Contains("problem 'cliff-walk': parameter 'gamma' must be a number"));
  CHECK_THROWS_WITH(mdp::problems::make_problem("cliff-walk:gamma=1,gamma=1"),
                    Catch::Contains("is given twice"));
}

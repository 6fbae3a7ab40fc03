// Learners declare their settings and refuse the others, as problems do.

#include <catch2/catch.hpp>

#include "mdp/learn/learner.hpp"
#include "mdp/learn/learner_parameters.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/util/parameters.hpp"

TEST_CASE("learners refuse the settings they do not declare, as problems do",
          "[util][parameters][learn]") {
  const auto& sarsa = mdp::algorithm_info("sarsa");
  CHECK(sarsa.reads("alpha"));
  CHECK_FALSE(sarsa.reads("lambda"));
  CHECK_THROWS_WITH(mdp::learner_config(sarsa, {{"lambda", "0.5"}}),
                    Catch::StartsWith("learner 'sarsa' has no parameter 'lambda' (parameters: "));
  CHECK_THROWS_WITH(mdp::learner_config(mdp::algorithm_info("td-lambda"), {{"lambda", "2"}}),
                    Catch::Contains("'lambda' must be in [0, 1]"));
  CHECK_THROWS_AS(mdp::problems::make_problem("cliff-walk:lambda=0.5"), mdp::InvalidArgument);
  CHECK_THROWS_WITH(mdp::problems::make_problem("cliff-walk:lambda=0.5"),
                    Catch::StartsWith("problem 'cliff-walk' has no parameter 'lambda'"));
  // Declared settings reach the configuration; the rest keep the declared defaults.
  const mdp::LearnerConfig c =
      mdp::learner_config(mdp::algorithm_info("sarsa-lambda"),
                          {{"lambda", "0.5"}, {"trace", "replacing"}, {"alpha", "1/n"}});
  CHECK(c.algorithm == "sarsa-lambda");
  CHECK(c.lambda == 0.5);
  CHECK(c.trace == mdp::TraceKind::replacing);
  CHECK(c.alpha.needs_counts());
  CHECK(c.exploration.parameter(0, 0) == 0.1);
  CHECK_THROWS_WITH(mdp::learner_config(mdp::algorithm_info("sarsa"), {{"temperature", "0.5"}}),
                    Catch::Contains("set exploration=softmax"));
}

TEST_CASE("every learner's declarations are well formed", "[util][parameters][learn]") {
  for (const auto& info : mdp::algorithms()) {
    INFO(info.name);
    CHECK(info.make);
    CHECK(info.reads("initial-value"));
    for (const auto& p : info.parameters) {
      CHECK_FALSE(p.description.empty());
      // Each default passes its own declaration.
      CHECK_NOTHROW(mdp::ParameterSet(info.name, info.parameters, {{p.name, p.default_value}}));
    }
    // A default configuration builds.
    CHECK(mdp::learner_config(info, {}).algorithm == info.name);
  }
}

#include <catch2/catch.hpp>
#include <cmath>
#include <map>
#include <vector>

#include "mdp/env/alias_table.hpp"
#include "mdp/env/mdp_environment.hpp"
#include "mdp/model/builder.hpp"
#include "mdp/model/error.hpp"

namespace {

// Pearson's chi-square statistic of observed counts against expected probabilities.
double chi_square(const std::vector<long>& observed, const std::vector<double>& p, long n) {
  double x2 = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double e = p[i] * static_cast<double>(n);
    x2 += (static_cast<double>(observed[i]) - e) * (static_cast<double>(observed[i]) - e) / e;
  }
  return x2;
}

// 99.9% quantiles of the chi-square distribution: a correct sampler exceeds them with
// probability 0.001, so with fixed seeds these checks fail only for a real bias.
constexpr double kChi2_999_df4 = 18.467;
constexpr double kChi2_999_df19 = 43.820;

}  // namespace

TEST_CASE("the alias table assigns exactly the given probabilities", "[env][alias]") {
  mdp::Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const auto n = 1 + rng.below(40);
    std::vector<double> w(n);
    double total = 0.0;
    for (auto& x : w) {
      x = rng.uniform() < 0.2 ? 0.0 : rng.uniform();  // some zero weights
      total += x;
    }
    if (total == 0.0) w[0] = total = 1.0;
    mdp::AliasTable t(w);
    for (std::uint32_t i = 0; i < n; ++i)
      CHECK(t.probability(i) == Approx(w[i] / total).margin(1e-14));
  }
}

TEST_CASE("alias sampling frequencies pass a chi-square test", "[env][alias]") {
  mdp::Rng setup(5);
  std::vector<double> w(20);
  double total = 0.0;
  for (auto& x : w) total += (x = 0.05 + setup.uniform());
  std::vector<double> p(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) p[i] = w[i] / total;
  mdp::AliasTable t(w);
  mdp::Rng rng(6);
  const long n = 400000;
  std::vector<long> counts(w.size(), 0);
  for (long i = 0; i < n; ++i) ++counts[t.sample(rng)];
  CHECK(chi_square(counts, p, n) < kChi2_999_df19);
}

TEST_CASE("bad alias weights are rejected", "[env][alias]") {
  CHECK_THROWS_AS(mdp::AliasTable(std::vector<double>{}), mdp::InvalidArgument);
  CHECK_THROWS_AS(mdp::AliasTable(std::vector<double>{0.0, 0.0}), mdp::InvalidArgument);
  CHECK_THROWS_AS(mdp::AliasTable(std::vector<double>{0.5, -0.1}), mdp::InvalidArgument);
  CHECK_THROWS_AS(mdp::AliasTable(std::vector<double>{NAN}), mdp::InvalidArgument);
}

TEST_CASE("MdpEnvironment samples successors and their rewards with the model's probabilities",
          "[env]") {
  // One state with a 5-way row (rewards tell the successors apart) and a deterministic row.
  mdp::MdpBuilder b;
  const auto hub = b.add_state("hub");
  std::vector<mdp::StateIndex> leaf;
  for (int i = 0; i < 5; ++i) leaf.push_back(b.add_state("leaf" + std::to_string(i)));
  const auto go = b.add_action("go"), stay = b.add_action("stay");
  const std::vector<double> p{0.5, 0.2, 0.15, 0.1, 0.05};
  for (int i = 0; i < 5; ++i) b.add_transition(hub, go, leaf[i], p[i], 10.0 * i);
  b.add_transition(hub, stay, hub, 1.0, -1.0);
  for (auto l : leaf) b.set_terminal(l);
  b.set_start_state(hub);
  const mdp::Mdp m = b.build();
  mdp::MdpEnvironment env(m);

  REQUIRE(env.actions(hub).size() == 2);
  CHECK(env.is_terminal(leaf[0]));
  for (int i = 0; i < 5; ++i) CHECK(env.sampler()->slot_probability(0, i) == Approx(p[i]));

  mdp::Rng rng(2024);
  const long n = 200000;
  std::vector<long> counts(5, 0);
  for (long i = 0; i < n; ++i) {
    REQUIRE(env.reset(rng) == hub);
    const mdp::StepResult r = env.step(0, rng);
    const int j = r.next - leaf[0];
    REQUIRE((j >= 0 && j < 5));
    REQUIRE(r.reward == 10.0 * j);  // the reward belongs to the sampled successor
    REQUIRE(r.terminated);
    REQUIRE_FALSE(r.truncated);
    ++counts[j];
  }
  CHECK(chi_square(counts, p, n) < kChi2_999_df4);

  // The deterministic row draws no random number: the generator is left untouched.
  env.reset(rng);
  mdp::Rng copy = rng;
  const auto r = env.step(1, rng);
  CHECK(r.next == hub);
  CHECK(r.reward == -1.0);
  CHECK(rng() == copy());
}

TEST_CASE("MdpEnvironment samples the start distribution and defaults to uniform", "[env]") {
  mdp::MdpBuilder b;
  for (int i = 0; i < 6; ++i) b.add_state("s" + std::to_string(i));
  const auto a = b.add_action("a");
  for (int i = 0; i < 5; ++i) b.add_transition(i, a, 5, 1.0, 0.0);
  b.set_terminal(5);
  {
    mdp::MdpBuilder b2 = b;
    b2.set_start({0.1, 0.2, 0.3, 0.25, 0.15, 0.0});
    const mdp::Mdp m = b2.build();
    mdp::MdpEnvironment env(m);
    CHECK(env.sampler()->start_note().empty());
    mdp::Rng rng(3);
    const long n = 200000;
    std::vector<long> counts(5, 0);
    for (long i = 0; i < n; ++i) ++counts[env.reset(rng)];
    CHECK(chi_square(counts, {0.1, 0.2, 0.3, 0.25, 0.15}, n) < kChi2_999_df4);
  }
  {
    const mdp::Mdp m = b.build();  // no start distribution: uniform over non-terminal states
    mdp::MdpEnvironment env(m);
    CHECK_FALSE(env.sampler()->start_note().empty());
    const auto& start = env.sampler()->start_distribution();
    for (int i = 0; i < 5; ++i) CHECK(start[i] == Approx(0.2));
    CHECK(start[5] == 0.0);
    mdp::Rng rng(4);
    const long n = 100000;
    std::vector<long> counts(6, 0);
    for (long i = 0; i < n; ++i) ++counts[env.reset(rng)];
    CHECK(counts[5] == 0);
    counts.pop_back();
    CHECK(chi_square(counts, std::vector<double>(5, 0.2), n) < kChi2_999_df4);
  }
}

TEST_CASE("MdpEnvironment truncates at the step limit and terminates at terminal states", "[env]") {
  // A chain s0 → s1 → s2 → end (terminal), one action, reward 1 per step.
  mdp::MdpBuilder b;
  for (int i = 0; i < 4; ++i) b.add_state("s" + std::to_string(i));
  const auto a = b.add_action("next");
  for (int i = 0; i < 3; ++i) b.add_transition(i, a, i + 1, 1.0, 1.0);
  b.set_terminal(3);
  b.set_start_state(0);
  const mdp::Mdp m = b.build();
  mdp::Rng rng(1);

  auto run = [&](std::int64_t limit) {
    mdp::MdpEnvironment env(m, limit);
    env.reset(rng);
    std::vector<mdp::StepResult> steps;
    for (;;) {
      steps.push_back(env.step(0, rng));
      if (steps.back().terminated || steps.back().truncated) break;
    }
    return steps;
  };
  const auto unlimited = run(0);
  REQUIRE(unlimited.size() == 3);
  CHECK(unlimited.back().terminated);
  CHECK_FALSE(unlimited.back().truncated);

  const auto cut = run(2);
  REQUIRE(cut.size() == 2);
  CHECK_FALSE(cut.back().terminated);
  CHECK(cut.back().truncated);
  CHECK(cut.back().next == 2);  // an ordinary state, to bootstrap from

  // Reaching the terminal state on the limit's last step is a termination, not a truncation.
  const auto exact = run(3);
  REQUIRE(exact.size() == 3);
  CHECK(exact.back().terminated);
  CHECK_FALSE(exact.back().truncated);

  // The limit counts steps of the current episode only: reset starts again.
  mdp::MdpEnvironment env(m, 2);
  env.reset(rng);
  env.step(0, rng);
  env.reset(rng);
  CHECK_FALSE(env.step(0, rng).truncated);
  CHECK(env.step(0, rng).truncated);

  CHECK_THROWS_AS(mdp::MdpEnvironment(m, -1), mdp::InvalidArgument);
  CHECK_THROWS_AS(env.reset_to(3, rng), mdp::InvalidArgument);  // terminal
  CHECK(env.reset_to(1, rng) == 1);
  CHECK(env.step(0, rng).next == 2);
}

TEST_CASE("clones share the sampler and keep their own state", "[env]") {
  mdp::MdpBuilder b;
  b.add_state("x");
  b.add_state("y");
  const auto a = b.add_action("a");
  b.add_transition(0, a, 1, 1.0, 0.0);
  b.add_transition(1, a, 0, 1.0, 0.0);
  b.set_start_state(0);
  const mdp::Mdp m = b.build();  // continuing: no terminal state
  mdp::MdpEnvironment env(m, 5);
  auto clone = env.clone();
  auto* typed = dynamic_cast<mdp::MdpEnvironment*>(clone.get());
  REQUIRE(typed);
  CHECK(typed->sampler() == env.sampler());
  CHECK(typed->max_episode_steps() == 5);
  mdp::Rng rng(0);
  env.reset(rng);
  env.step(0, rng);
  clone->reset(rng);
  CHECK(env.observation() == 1);
  CHECK(clone->observation() == 0);
  CHECK(clone->model() == &m);
}

TEST_CASE("a uniform model's offsets are computed, and they are the ones the model stores",
          "[env]") {
  // On a model where every state has A rows and every row n nonzeros the sampler and the
  // learners' layout compute row and slot offsets (s·A + a, k·n) instead of loading them. Each
  // model below is checked against its own stored offsets, and each row is sampled: the
  // reward 100·s + 10·a + s' names the row the outcome came from, so a wrong offset would
  // show as a reward of another row, and a chi-square test checks the frequencies.
  auto build = [](bool uniform) {
    mdp::MdpBuilder b;
    b.add_states(4);
    for (int a = 0; a < 3; ++a) b.add_action("a" + std::to_string(a));
    const std::vector<double> p{0.5, 0.3, 0.2};
    for (mdp::StateIndex s = 0; s < 4; ++s)
      for (int a = 0; a < 3; ++a) {
        // Not uniform: state 1 has two actions, and row (2, 0) has a single successor.
        if (!uniform && s == 1 && a == 2) continue;
        if (!uniform && s == 2 && a == 0) {
          b.add_transition(s, a, 3, 1.0, 100.0 * s + 10.0 * a + 3);
          continue;
        }
        for (int j = 0; j < 3; ++j) {
          const mdp::StateIndex t = (s + 1 + j) % 4;
          b.add_transition(s, a, t, p[j], 100.0 * s + 10.0 * a + t);
        }
      }
    b.set_start_state(0);
    return b.build();
  };
  for (const bool uniform : {true, false}) {
    INFO((uniform ? "uniform" : "not uniform"));
    const mdp::Mdp m = build(uniform);
    mdp::MdpEnvironment env(m);
    const mdp::ActionLayout layout(env);
    mdp::Rng rng(7);
    for (mdp::StateIndex s = 0; s < m.num_states(); ++s) {
      CHECK(layout.begin(s) == m.row_begin(s));
      CHECK(layout.end(s) == m.row_end(s));
      CHECK(layout.size(s) == m.num_actions_in(s));
      for (int a = 0; a < m.num_actions_in(s); ++a) {
        const mdp::RowIndex k = m.row_begin(s) + a;
        CHECK(env.sampler()->row(s, a) == k);
        const long n = 30000;
        std::vector<long> counts(static_cast<std::size_t>(m.nz_end(k) - m.nz_begin(k)), 0);
        std::vector<double> p;
        for (mdp::NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
          p.push_back(m.probabilities()[j]);
        for (long i = 0; i < n; ++i) {
          env.reset_to(s, rng);
          const mdp::StepResult r = env.step(a, rng);
          REQUIRE(r.reward == 100.0 * s + 10.0 * a + r.next);
          mdp::NonzeroIndex j = m.nz_begin(k);
          while (j < m.nz_end(k) && m.next_states()[j] != r.next) ++j;
          REQUIRE(j < m.nz_end(k));
          ++counts[static_cast<std::size_t>(j - m.nz_begin(k))];
        }
        // df = 2: the 99.9% quantile is 13.816.
        if (counts.size() == 3) CHECK(chi_square(counts, p, n) < 13.816);
      }
    }
  }
}

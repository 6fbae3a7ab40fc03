#include "mdp/lab/walkthrough_tile_coding.hpp"

#include "mdp/approx/features.hpp"
#include "mdp/lab/format.hpp"
#include "mdp/learn/linear_control.hpp"
#include "mdp/learn/vector_catalogue.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/mountain_car.hpp"

namespace mdp::lab {

namespace {

std::vector<WalkthroughOption> declare_tile_coding(TileCodingWalkthroughOptions& o) {
  return {
      {"--x", "Position x of the state, in [-1.2, 0.5]", &o.x},
      {"--v", "Velocity v of the state, in [-0.07, 0.07]", &o.v},
      {"--action", "The action taken: 0 reverse, 1 zero, 2 forward", &o.action},
      {"--alpha", "Step size α (each active tile moves by α/tilings)", &o.alpha},
      {"--tilings", "Number of tilings", &o.tilings, true, OptionBound::positive},
      {"--tiles", "Tiles across each dimension, per tiling", &o.tiles, true, OptionBound::positive},
      {"--initial", "The constant q0 of every estimate before the update", &o.initial},
      {"--seed,-s", "Seed of the tie-breaking draw for A'", &o.seed}};
}

std::string tc_coords(const std::vector<std::int64_t>& c) {
  std::string s = "(";
  for (std::size_t i = 0; i < c.size(); ++i) s += (i ? ", " : "") + std::to_string(c[i]);
  return s + ")";
}

}  // namespace

Narration narrate_tile_coding(const TileCodingWalkthroughOptions& o) {
  if (o.action < 0 || o.action > 2)
    throw InvalidArgument("--action must be 0 (reverse), 1 (zero) or 2 (forward)");
  if (o.tilings > 64 || o.tiles > 1000)
    throw InvalidArgument("--tilings at most 64 and --tiles at most 1000 for a walkthrough");
  const problems::MountainCarTask car;
  const int n = static_cast<int>(o.tilings), k = static_cast<int>(o.tiles);
  const std::vector<double> low{-1.2, -0.07}, high{0.5, 0.07};
  TileCoder coder(n, {k, k}, low, high, n * (k + 1) * (k + 1));
  const std::vector<double> s{o.x, o.v};

  Narration nar;
  nar.name = "tile-coding";
  nar.intro = "Tile coding on mountain car (S&B §9.5.4, Example 10.1): " + std::to_string(n) +
              " tilings of " + std::to_string(k) + "x" + std::to_string(k) +
              " tiles over x in [-1.2, 0.5] and v in [-0.07, 0.07], tiling t shifted by t*(1, 3)/" +
              std::to_string(n) + " of a tile; then one semi-gradient Sarsa update (§10.1).\n" +
              "State s = (x, v) = (" + num(o.x, 6) + ", " + num(o.v, 6) + "): scaled f = (" +
              num((o.x - low[0]) / (high[0] - low[0]) * k, 6) + ", " +
              num((o.v - low[1]) / (high[1] - low[1]) * k, 6) + ") tile widths.\n";
  nar.setup = {{"x", o.x},     {"v", o.v},   {"action", o.action},  {"alpha", o.alpha},
               {"tilings", n}, {"tiles", k}, {"initial", o.initial}};

  NarrationSection feat;
  feat.key = "features";
  feat.heading =
      "x(s): one active tile per tiling (coordinates, then the index the hash table gives)\n";
  feat.noun = "tilings";
  SparseFeatures x;
  coder.features(s, x);
  for (int t = 0; t < n; ++t) {
    const auto c = coder.coordinates(s, t);
    NarrationStep st;
    st.text = "tiling " + std::to_string(t) + ": tile " + tc_coords(c) + " -> feature " +
              std::to_string(x.index[static_cast<std::size_t>(t)]) + "\n";
    st.data = {{"tiling", t}, {"coordinates", c}, {"index", x.index[static_cast<std::size_t>(t)]}};
    feat.steps.push_back(std::move(st));
  }
  nar.sections.push_back(std::move(feat));

  // One step of the true dynamics, learnt by the library's own sarsa-linear (ε = 0: A' is
  // greedy, ties broken by a draw from Rng(seed)).
  const problems::MountainCarState next = car.dynamics().step({o.x, o.v}, o.action);
  const bool terminal = car.dynamics().at_goal(next);
  const std::vector<double> s2{next.x, next.v};
  Rng rng(o.seed, 0);
  const VectorAlgorithmInfo& info = vector_algorithm_info("sarsa-linear");
  auto learner = make_vector_learner(
      info, car,
      {{"features", "tiles:tilings=" + std::to_string(n) + ",tiles=" + std::to_string(k)},
       {"alpha", num(o.alpha, 17)},
       {"epsilon", "0"},
       {"initial-value", num(o.initial, 17)}},
      rng);
  std::vector<double> q(3), q2(3), after(3);
  learner->action_values(s, q);
  learner->action_values(s2, q2);
  learner->start_episode(s);
  VectorTransition tr;
  tr.action = o.action;
  tr.reward = -1.0;
  tr.next = s2;
  tr.terminated = terminal;
  learner->observe(tr, rng);
  const int a2 = learner->act(rng);  // the A' the update bootstrapped from
  learner->action_values(s, after);
  const auto& lin = static_cast<const LinearControlLearner&>(*learner);
  const double delta = tr.reward + (terminal ? 0.0 : q2[static_cast<std::size_t>(a2)]) -
                       q[static_cast<std::size_t>(o.action)];
  const double w0 = lin.weights()[static_cast<std::size_t>(o.action) * lin.dimension() +
                                  static_cast<std::size_t>(x.index[0])];
  NarrationSection upd;
  upd.key = "update";
  upd.heading = "One semi-gradient Sarsa step (sarsa-linear): w <- w + (alpha/" +
                std::to_string(n) + ")[R + q(S',A') - q(S,A)] x(S,A)\n";
  upd.noun = "lines";
  auto line = [&](std::string text, nlohmann::json data) {
    upd.steps.push_back({std::move(text) + "\n", std::move(data), std::nullopt});
  };
  line("S' = (" + num(next.x, 8) + ", " + num(next.v, 8) + ")" + (terminal ? " (the goal)" : "") +
           ", R = -1",
       {{"next", {next.x, next.v}}, {"reward", -1.0}, {"terminal", terminal}});
  line("q(S, " + std::to_string(o.action) + ") = " + num(q[static_cast<std::size_t>(o.action)], 6) +
           "; A' = " + std::to_string(a2) +
           " (greedy), q(S', A') = " + num(terminal ? 0.0 : q2[static_cast<std::size_t>(a2)], 6),
       {{"q", q[static_cast<std::size_t>(o.action)]}, {"next_action", a2}});
  line("delta = R + q(S',A') - q(S,A) = " + num(delta, 6), {{"delta", delta}});
  line("each of the " + std::to_string(n) + " active weights of action " +
           std::to_string(o.action) + " is now " + num(w0, 6) + " (alpha/" + std::to_string(n) +
           " * delta = " + num(o.alpha / n * delta, 6) + ")",
       {{"weight_after", w0}});
  line("q(S, " + std::to_string(o.action) +
           ") afterwards = " + num(after[static_cast<std::size_t>(o.action)], 6) +
           " (moved by alpha*delta = " + num(o.alpha * delta, 6) + ")",
       {{"q_after", after[static_cast<std::size_t>(o.action)]}});
  nar.sections.push_back(std::move(upd));
  nar.conclusion = "With " + std::to_string(n) +
                   " tilings each update moves q(S, a) by exactly alpha*delta, and every state "
                   "sharing some of these tiles moves by the shared fraction: generalisation.\n";
  nar.result = {{"delta", delta}, {"q_after", after[static_cast<std::size_t>(o.action)]}};
  return nar;
}

WalkthroughInfo tile_coding_walkthrough() {
  return make_walkthrough(
      "tile-coding", "One tile-coded feature vector and one semi-gradient Sarsa update",
      "Mountain car (S&B Example 10.1) with the book's 8 tilings of 8x8 tiles by default.",
      &declare_tile_coding, &narrate_tile_coding);
}

}  // namespace mdp::lab

#include "mdp/problems/mountain_car_grid.hpp"

#include <algorithm>

#include "mdp/model/error.hpp"
#include "mdp/solve/solver.hpp"
#include "mdp/sysid/cell_sampling.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::problems {

StateIndex MountainCarGrid::cell_of(MountainCarState s) const noexcept {
  if (s.x >= grid.high()[0]) return goal;
  const double obs[2] = {s.x, s.v};
  return grid.cell_of(obs);
}

int MountainCarGrid::action(MountainCarState s) const noexcept {
  const StateIndex c = cell_of(s);
  return c == goal ? 1 : policy[static_cast<std::size_t>(c)];
}

MountainCarGrid solve_mountain_car_grid(const MountainCarGridOptions& o) {
  if (o.x_cells < 2 || o.v_cells < 2)
    throw InvalidArgument("mountain-car grid: at least 2 cells per dimension");
  if (o.samples < 1) throw InvalidArgument("mountain-car grid: samples must be at least 1");
  const MountainCarDynamics& d = o.dynamics;
  const GridDiscretiser grid({d.x_min, -d.v_max}, {d.x_max, d.v_max}, {o.x_cells, o.v_cells},
                             {"x", "v"});
  const StateIndex goal = grid.num_cells();
  std::vector<std::string> names = grid.cell_names();
  names.push_back("goal");
  ModelSpace space = ModelSpace::uniform(std::move(names), {"reverse", "zero", "forward"}, {goal});
  space.discount = o.gamma;
  space.name = "mountain-car grid " + std::to_string(o.x_cells) + "x" + std::to_string(o.v_cells);
  ModelLearner learner(std::move(space));

  const double wx = (d.x_max - d.x_min) / o.x_cells, wv = 2 * d.v_max / o.v_cells;
  CellSampler sampler;
  sampler.dimension = 2;
  sampler.sample_state = [&, wx, wv](StateIndex cell, Rng& rng, std::span<double> x) {
    const auto ix = static_cast<int>(cell / o.v_cells), iv = static_cast<int>(cell % o.v_cells);
    x[0] = d.x_min + (ix + rng.uniform(0.0, 1.0)) * wx;
    x[1] = -d.v_max + (iv + rng.uniform(0.0, 1.0)) * wv;
  };
  sampler.step = [&](std::span<const double> x, int action, Rng&) {
    const MountainCarState n = d.step({x[0], x[1]}, action);
    if (d.at_goal(n)) return SampledStep{-1.0, goal};
    const double obs[2] = {n.x, n.v};
    return SampledStep{-1.0, grid.cell_of(obs)};
  };
  CellSamplingOptions so;
  so.samples_per_pair = o.samples;
  so.seed = o.seed;
  so.observer = o.observer;
  const CellSamplingReport rep = sample_uniform_in_cells(learner, sampler, so);
  MountainCarGrid g{grid,        goal, learner.build(UnvisitedPolicy::pessimistic()),
                    {},          {},   rep.transitions,
                    rep.partial, 0.0};
  if (g.partial) return g;
  SolveOptions sopt;
  sopt.epsilon = o.epsilon;
  sopt.record_trace = false;
  const Stopwatch clock;
  // Policy iteration: the discount-1 path certifies by exact evaluation anyway, and on a
  // 40,000-cell model a handful of improvement steps is what it needs.
  g.solution = solve(g.learned.mdp, SolveMethod::policy_iteration, sopt);
  g.solve_seconds = clock.seconds();
  const Mdp& m = g.learned.mdp;
  g.policy.assign(static_cast<std::size_t>(goal), 1);
  for (StateIndex s = 0; s < goal; ++s)
    if (g.solution.policy[s] != kNoRow)
      g.policy[static_cast<std::size_t>(s)] =
          static_cast<int>(g.solution.policy[s] - m.row_begin(s));
  return g;
}

MountainCarFlights fly_mountain_car(const MountainCarDynamics& dynamics,
                                    const std::function<int(MountainCarState)>& policy, int flights,
                                    std::uint64_t seed, int max_steps,
                                    std::uint64_t stream_offset) {
  if (flights < 1 || max_steps < 1)
    throw InvalidArgument("mountain-car flights: at least one flight of at least one step");
  MountainCarFlights out;
  out.flights = flights;
  std::vector<double> ok;
  for (int i = 0; i < flights; ++i) {
    Rng rng(seed, stream_offset + static_cast<std::uint64_t>(i));
    MountainCarState s{rng.uniform(-0.6, -0.4), 0.0};
    out.starts.push_back(s);
    int t = 0;
    while (t < max_steps && !dynamics.at_goal(s)) {
      const int a = std::clamp(policy(s), 0, 2);
      s = dynamics.step(s, a);
      ++t;
    }
    out.step_counts.push_back(t);
    if (dynamics.at_goal(s)) {
      ++out.successes;
      ok.push_back(t);
    }
  }
  out.success_rate = static_cast<double>(out.successes) / flights;
  out.steps = summarize(ok);
  return out;
}

}  // namespace mdp::problems

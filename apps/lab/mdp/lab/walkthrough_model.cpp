// The learned-model walkthrough: samples → counts → P̂ → exact solve, on a small grid of
// the pendulum-balance task (docs/pendulum.md), and the solved policy flown on the true plant.
// The samples are the uniform-in-cell design's own (mdp/sysid/sampling_trace.hpp).

#include "mdp/lab/walkthrough_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "mdp/lab/format.hpp"
#include "mdp/model/error.hpp"
#include "mdp/problems/pendulum_model.hpp"
#include "mdp/solve/solver.hpp"
#include "mdp/sysid/sampling_trace.hpp"

namespace mdp::lab {

namespace {

// A flight summary as text: "20/20 stayed up for 300 s; mean time up 300 s".
std::string flight_text(const mdp::problems::FlightResult& f) {
  double mean_up = 0.0;
  for (int s : f.steps_up) mean_up += s * f.seconds_per_step / static_cast<double>(f.flights);
  return fmt::format("{}/{} stayed up the whole {} s; mean time up {} s", f.successes, f.flights,
                     wnum(f.steps * f.seconds_per_step), wnum(mean_up, 4));
}

nlohmann::json flight_json(const mdp::problems::FlightResult& f) {
  double mean_up = 0.0;
  for (int s : f.steps_up) mean_up += s * f.seconds_per_step / static_cast<double>(f.flights);
  return {{"flights", f.flights},       {"seconds", f.steps * f.seconds_per_step},
          {"successes", f.successes},   {"success_rate", f.success_rate},
          {"mean_seconds_up", mean_up}, {"mean_reward_per_step", f.mean_reward_per_step}};
}

// The cells as a grid for the page, from their centres: θ across (left to right), ω up the
// rows (fast positive at the top); FAIL is only in the table.
problems::GridLayout cell_grid(const mdp::problems::PendulumTask& task,
                               const std::vector<std::string>& names) {
  std::vector<double> thetas, omegas;
  const StateIndex fail = task.fail_state();
  for (StateIndex s = 0; s < task.num_states(); ++s) {
    if (s == fail) continue;
    const auto c = task.cell_centre(s);
    thetas.push_back(c.theta);
    omegas.push_back(c.omega);
  }
  auto distinct = [](std::vector<double> xs) {
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    return xs;
  };
  const std::vector<double> th = distinct(thetas), om = distinct(omegas);
  problems::GridLayout g;
  g.rows = static_cast<int>(om.size());
  g.cols = static_cast<int>(th.size());
  g.cell_state.assign(static_cast<std::size_t>(g.rows * g.cols), -1);
  g.cell_kind.assign(g.cell_state.size(), '.');
  for (StateIndex s = 0; s < task.num_states() && s < static_cast<StateIndex>(names.size()); ++s) {
    if (s == fail) continue;
    const auto c = task.cell_centre(s);
    const auto col = std::lower_bound(th.begin(), th.end(), c.theta) - th.begin();
    const auto row = static_cast<std::ptrdiff_t>(om.size()) - 1 -
                     (std::lower_bound(om.begin(), om.end(), c.omega) - om.begin());
    g.cell_state[static_cast<std::size_t>(row * g.cols + col)] = s;
  }
  g.column_caption = "θ";
  return g;
}

}  // namespace

Narration narrate_learned_model(const LearnedModelWalkthroughOptions& a) {
  namespace pp = mdp::problems;
  pp::PendulumTask task = pp::PendulumTask::balance();
  task.angle_cells = a.angle_cells;
  task.velocity_cells = a.velocity_cells;
  task.forces = pp::parse_force_list(a.forces);
  task.validate();
  if (task.num_states() > 200)
    throw mdp::InvalidArgument(fmt::format(
        "a walkthrough writes out every (cell, force): {} × {} cells is more than 200 states "
        "(`mdplab pendulum` learns large grids)",
        a.angle_cells, a.velocity_cells));
  if (a.samples < 1 || a.samples > 1000)
    throw mdp::InvalidArgument("--samples must be between 1 and 1000, got " +
                               std::to_string(a.samples));
  if (a.flights < 1) throw mdp::InvalidArgument("--flights must be positive");

  // Samples → counts → P̂: the pendulum's own uniform-in-cell learner, with every sample kept.
  mdp::ModelLearner learner(task.model_space());
  const mdp::CellSampler sampler = pp::pendulum_cell_sampler(task);
  mdp::CellSamplingOptions so;
  so.samples_per_pair = a.samples;
  so.seed = a.seed;
  const mdp::CellSamplingTrace trace = mdp::trace_uniform_in_cells(learner, sampler, so);
  const mdp::LearnedModel model = learner.build(pp::pendulum_unvisited_policy(task));
  const mdp::Mdp& m = model.mdp;
  const auto names = task.state_names();
  const auto forces = task.action_names();
  const double dth = std::numbers::pi / task.angle_cells,
               dw = 2.0 * task.velocity_limit / task.velocity_cells;

  Narration n;
  n.name = "learned-model";
  n.intro = fmt::format(
      "Learning a model from samples, then solving it exactly: pendulum-balance "
      "(docs/pendulum.md)\n"
      "on a small grid — {} angle cells on (−π/2, π/2) × {} velocity cells on [−{}, {}] rad/s,\n"
      "plus FAIL: {} states; forces {} N, each with U(−{}, {}) N of actuator noise; γ = {}.\n"
      "Reward −(θ'/(π/2))² per step, {} on falling past horizontal (FAIL).\n\n"
      "The uniform-in-cell design (lib/mdp/sysid): for every (cell s, force a), draw N = {}\n"
      "states uniformly inside the cell, simulate one step of the true plant from each, and\n"
      "record the successor's cell s'. Maximum likelihood then gives\n"
      "  P̂(s'|s,a) = n(s,a,s')/n(s,a)     R̂(s,a,s') = the mean reward seen on s → s'\n"
      "and the learned MDP is solved exactly. Seed {}.\n\n",
      task.angle_cells, task.velocity_cells, wnum(task.velocity_limit), wnum(task.velocity_limit),
      task.num_states(), a.forces, wnum(task.simulator.noise), wnum(task.simulator.noise),
      wnum(task.gamma), wnum(-1.0 / (1.0 - task.gamma)), a.samples, a.seed);
  n.setup = {{"task", "pendulum-balance"},
             {"angle_cells", task.angle_cells},
             {"velocity_cells", task.velocity_cells},
             {"forces", task.forces},
             {"noise", task.simulator.noise},
             {"gamma", task.gamma},
             {"samples_per_pair", a.samples},
             {"seed", a.seed},
             {"states", task.num_states()}};

  NarrationSection sec;
  sec.key = "pairs";
  sec.noun = "pairs";
  std::vector<char> shown(names.size(), a.cells.empty());
  for (const std::string& c : a.cells) {
    const auto it = std::find(names.begin(), names.end(), c);
    if (it == names.end() || *it == "FAIL")
      throw mdp::InvalidArgument("--cell: '" + c + "' is not a cell of this grid (cells are " +
                                 names.front() + " … " + names[names.size() - 2] + ")");
    shown[static_cast<std::size_t>(it - names.begin())] = 1;
  }
  for (std::size_t k = 0; k < trace.pairs.size(); ++k) {
    const mdp::PairSamples& p = trace.pairs[k];
    if (!shown[static_cast<std::size_t>(p.cell)]) continue;
    const auto c = task.cell_centre(p.cell);
    const std::string s = names[static_cast<std::size_t>(p.cell)];
    const std::string f = forces[static_cast<std::size_t>(p.action)];
    std::string text = fmt::format(
        "Pair {} of {}: cell {} (θ ∈ [{}, {}), ω ∈ [{}, {})), force {} — {} samples\n", k + 1,
        trace.pairs.size(), s, wnum(c.theta - dth / 2, 3), wnum(c.theta + dth / 2, 3),
        wnum(c.omega - dw / 2, 3), wnum(c.omega + dw / 2, 3), f, p.samples.size());
    nlohmann::json samples = nlohmann::json::array();
    std::vector<std::vector<std::string>> rows{{"θ", "ω", "→ s'", "reward"}};
    for (const auto& x : p.samples) {
      rows.push_back({wnum(x.state[0], 4), wnum(x.state[1], 4),
                      names[static_cast<std::size_t>(x.next)], wnum(x.reward, 4)});
      samples.push_back({{"theta", x.state[0]},
                         {"omega", x.state[1]},
                         {"next", names[static_cast<std::size_t>(x.next)]},
                         {"reward", x.reward}});
    }
    for (const auto& line : split_lines(table(rows))) text += "    " + line + "\n";
    // The row the learner built for (s, a): its successors are the counts' P̂ and R̂.
    const mdp::RowIndex row = m.row_begin(p.cell) + p.action;
    std::vector<std::vector<std::string>> est{{"s'", "n(s,a,s')", "P̂ = n/N", "R̂ = mean"}};
    nlohmann::json counts = nlohmann::json::object(), phat = nlohmann::json::object(),
                   rhat = nlohmann::json::object();
    for (mdp::NonzeroIndex j = m.nz_begin(row); j < m.nz_end(row); ++j) {
      const mdp::StateIndex nx = m.next_states()[j];
      const std::int64_t cnt = learner.count(p.cell, p.action, nx);
      const std::string nn = names[static_cast<std::size_t>(nx)];
      est.push_back(
          {nn, std::to_string(cnt), wnum(m.probabilities()[j], 4), wnum(m.rewards()[j], 4)});
      counts[nn] = cnt;
      phat[nn] = m.probabilities()[j];
      rhat[nn] = m.rewards()[j];
    }
    text += "  counts → estimates:\n";
    for (const auto& line : split_lines(table(est))) text += "    " + line + "\n";
    text += fmt::format("  r̂(s,a) = Σ P̂·R̂ = {}\n\n", wnum(m.expected_rewards()[row], 4));
    StepView view;
    view.title = fmt::format("Pair {} of {}: cell {}, force {}", k + 1, trace.pairs.size(), s, f);
    view.values.assign(3, std::vector<double>(names.size(), std::nan("")));
    for (mdp::NonzeroIndex j = m.nz_begin(row); j < m.nz_end(row); ++j) {
      const auto nx = static_cast<std::size_t>(m.next_states()[j]);
      view.values[0][nx] = m.probabilities()[j];
      view.values[1][nx] = static_cast<double>(learner.count(p.cell, p.action, m.next_states()[j]));
      view.values[2][nx] = m.rewards()[j];
    }
    view.highlight = {p.cell};
    view.mark = "sampled";
    view.computation = computation_lines(text);
    view.line = 3;
    sec.steps.push_back({text,
                         {{"pair", k + 1},
                          {"cell", s},
                          {"force", f},
                          {"samples", samples},
                          {"counts", counts},
                          {"p_hat", phat},
                          {"r_hat", rhat},
                          {"expected_reward", m.expected_rewards()[row]}},
                         std::move(view)});
  }
  sec.pseudocode = {
      "for every cell s and force a (the uniform-in-cell design):",
      "  draw N states x uniformly inside cell s",
      "  from each x, simulate one step of the true plant with force a; s' ← the cell reached",
      "  n(s,a,s') ← how many land in s';  P̂(s'|s,a) ← n(s,a,s')/N",
      "  R̂(s,a,s') ← the mean reward of the samples that land in s'",
      "solve the learned MDP (P̂, R̂) exactly; fly its policy on the true plant",
  };
  n.sections.push_back(std::move(sec));
  n.page = {names, {"P̂(s'|s,a)", "n(s,a,s')", "R̂(s,a,s')"}, cell_grid(task, names)};

  // The exact solve of the learned model, and the policy flown on the true plant.
  mdp::SolveOptions o;
  o.epsilon = 1e-9;
  const mdp::Solution sol = mdp::solve(m, mdp::SolveMethod::policy_iteration, o);
  pp::FlightOptions fo;
  fo.flights = a.flights;
  fo.steps = task.episode_steps;
  fo.seed = a.seed;
  const pp::FlightResult flown = pp::fly_policy(task, pp::cell_policy(m, sol.policy), fo);
  // For comparison: no force at all (the pole just falls), flown the same way.
  int zero = 0;
  for (std::size_t i = 0; i < task.forces.size(); ++i)
    if (std::abs(task.forces[i]) < std::abs(task.forces[static_cast<std::size_t>(zero)]))
      zero = static_cast<int>(i);
  pp::CellPolicy idle(static_cast<std::size_t>(task.num_states()), zero);
  idle[static_cast<std::size_t>(task.fail_state())] = -1;
  const pp::FlightResult idle_flown = pp::fly_policy(task, idle, fo);

  // The value and the policy on the grid: θ across, ω down (fast clockwise at the top).
  std::vector<std::string> head{"ω \\ θ"};
  for (int i = 0; i < task.angle_cells; ++i)
    head.push_back(wnum(-std::numbers::pi / 2 + (i + 0.5) * dth, 2));
  std::vector<std::vector<std::string>> vgrid{head}, pgrid{head};
  nlohmann::json vj = nlohmann::json::object(), pj = nlohmann::json::object();
  for (int j = task.velocity_cells - 1; j >= 0; --j) {
    const double w = -task.velocity_limit + (j + 0.5) * dw;
    std::vector<std::string> vr{wnum(w, 2)}, pr{wnum(w, 2)};
    for (int i = 0; i < task.angle_cells; ++i) {
      // The cell whose centre is (θ_i, ω_j), found through the task's own lookup.
      const mdp::StateIndex s = task.cell_of({-std::numbers::pi / 2 + (i + 0.5) * dth, w});
      const auto si = static_cast<std::size_t>(s);
      vr.push_back(wnum(sol.value[si], 4));
      pr.push_back(m.row_action_name(sol.policy[si]));
      vj[names[si]] = sol.value[si];
      pj[names[si]] = m.row_action_name(sol.policy[si]);
    }
    vgrid.push_back(vr);
    pgrid.push_back(pr);
  }
  n.conclusion = fmt::format(
      "The learned model: {} states, {} rows, {} simulated transitions (N = {} per row), {} "
      "rows without data.\n\n"
      "Solved exactly by policy iteration in {} iterations; every value within {} of the\n"
      "learned model's optimum V̂*:\n\n{}\n"
      "The greedy policy (the force in each cell):\n\n{}\n"
      "Flown on the true noisy plant, {} flights from θ, ω ~ U(−{}, {}):\n"
      "  the learned model's policy: {}\n"
      "  no force (F0 everywhere):   {}\n",
      m.num_states(), m.num_rows(), model.transitions, a.samples, model.unvisited_rows,
      sol.iterations, num(sol.error_bound, 2), table(vgrid), table(pgrid), a.flights,
      wnum(task.start_half_width), wnum(task.start_half_width), flight_text(flown),
      flight_text(idle_flown));
  n.result = {{"states", m.num_states()},
              {"rows", m.num_rows()},
              {"transitions", model.transitions},
              {"unvisited_rows", model.unvisited_rows},
              {"solution",
               {{"method", mdp::to_string(sol.method)},
                {"iterations", sol.iterations},
                {"error_bound", sol.error_bound},
                {"V", vj},
                {"policy", pj}}},
              {"flights", {{"policy", flight_json(flown)}, {"no_force", flight_json(idle_flown)}}}};
  return n;
}

namespace {

std::vector<WalkthroughOption> declare_learned_model(LearnedModelWalkthroughOptions& o) {
  WalkthroughOption cells{"--cell",
                          "Narrate only the pairs of these cells (e.g. th0_w0,th1_w0: θ ≈ k·π/n_θ, "
                          "ω ≈ j·4/n_ω cells from the centre)",
                          &o.cells, false};
  cells.delimiter = ',';
  return {
      {"--angle-cells", "Angle cells on (-π/2, π/2) (odd)", &o.angle_cells},
      {"--velocity-cells", "Velocity cells on [-2, 2] rad/s (odd)", &o.velocity_cells},
      {"--forces", "The forces in newtons, e.g. -50/0/50", &o.forces},
      {"--samples,-N", "States drawn per (cell, force)", &o.samples},
      cells,
      {"--seed,-s", "Seed of the samples and the flights", &o.seed},
      {"--flights", "Flights of 300 s on the true plant", &o.flights},
  };
}

}  // namespace

WalkthroughInfo learned_model_walkthrough() {
  return make_walkthrough(
      "learned-model",
      "Samples -> counts -> P-hat -> exact solve: a small pendulum-balance model learned from its "
      "simulator, solved, and flown on the true plant",
      "Each step is one (cell, force) pair: its N samples, the counts, P-hat and R-hat. "
      "--steps K shows the first K pairs; the solve and the flights are always shown. The "
      "full-size task is `mdplab pendulum` (docs/pendulum.md).",
      &declare_learned_model, &narrate_learned_model);
}

}  // namespace mdp::lab

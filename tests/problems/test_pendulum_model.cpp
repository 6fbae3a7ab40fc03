// The pendulum from a learned model, flown on the true noisy simulator, and system
// identification of its plant.
//
// These are statistical tests with fixed seeds. Each success rate is a fraction of 100
// independent noisy flights; the prototype of the notes (§5) reached 100/100 in every
// configuration, so a bar of 95/100 leaves room for an unlucky seed while any real defect
// (a wrong sign, a bad cell mapping, a broken model) drops the rate to near 0.

#include <omp.h>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "mdp/model/error.hpp"
#include "mdp/problems/pendulum_model.hpp"
#include "mdp/problems/pendulum_sysid.hpp"
#include "mdp/problems/registry.hpp"
#include "mdp/solve/value_iteration.hpp"

using namespace mdp::problems;

namespace {

CellPolicy solve_policy(const mdp::Mdp& m) {
  mdp::SolveOptions so;
  so.epsilon = 1e-6;
  so.record_trace = false;
  return cell_policy(m, mdp::value_iteration(m, so).policy);
}

FlightResult fly(const PendulumTask& t, const CellPolicy& p, int flights, int steps,
                 std::uint64_t seed) {
  FlightOptions fo;
  fo.flights = flights;
  fo.steps = steps;
  fo.seed = seed;
  return fly_policy(t, p, fo);
}

}  // namespace

TEST_CASE("balance from the count model stays up 300 s in 95 of 100 starts",
          "[problems][pendulum][slow]") {
  const PendulumTask task = PendulumTask::balance();
  PendulumModelOptions mo;
  mo.samples = 30;  // notes §5: N = 30 already balances 100/100 (nnz 25 302)
  mo.seed = 1;
  const PendulumModel model = learn_pendulum_model_uniform(task, mo);
  const mdp::Mdp& m = model.learned.mdp;
  CHECK(m.num_states() == 1324);
  CHECK(m.num_rows() == 1323 * 5);
  CHECK(model.simulator_transitions == 1323 * 5 * 30);
  CHECK(model.learned.unvisited_rows == 0);
  CHECK(model.learned.min_row_samples == 30);
  // The notes' prototype had 25 302 nonzeros at N = 30; a different random stream gives a
  // slightly different count (the successor sets are random), within a few percent.
  CHECK(m.num_nonzeros() == Approx(25302).epsilon(0.04));
  const FlightResult f = fly(task, solve_policy(m), 100, 3000, 1);
  INFO("success " << f.successes << "/100, mean |theta| " << f.mean_abs_theta_last_10s);
  CHECK(f.successes >= 95);
  // The quad reward balances tightly (notes: mean |θ| 0.016–0.022 rad over the last 10 s).
  CHECK(f.mean_abs_theta_last_10s < 0.04);
}

TEST_CASE("balance from the fitted model stays up 300 s in 95 of 100 starts",
          "[problems][pendulum][slow]") {
  const PendulumTask task = PendulumTask::balance();
  // 2 × 5 s of noisy data, the default of `mdplab pendulum --model fitted`.
  PendulumRecordingOptions ro;
  ro.seed = 1;
  const auto data = record_pendulum_data(task.simulator, ro);
  const PendulumFit fit = fit_pendulum_plant(data, task.simulator);
  PendulumTask fitted = task;
  fitted.simulator.plant = fit.plant;
  PendulumModelOptions mo;
  mo.samples = 30;
  const PendulumModel model = learn_pendulum_model_uniform(fitted, mo);
  // Flown on the TRUE plant, not the fitted one.
  const FlightResult f = fly(task, solve_policy(model.learned.mdp), 100, 3000, 2);
  INFO("fitted m " << fit.plant.m << " M " << fit.plant.M << " l " << fit.plant.l << "; success "
                   << f.successes << "/100");
  CHECK(f.successes >= 95);
}

TEST_CASE("swingup from the count model reaches upright in every run",
          "[problems][pendulum][slow]") {
  const PendulumTask task = PendulumTask::swingup();
  PendulumModelOptions mo;
  mo.samples = 200;  // notes §5: N = 200, |ω| ~ U(0, 10]
  const PendulumModel model = learn_pendulum_model_uniform(task, mo);
  CHECK(model.learned.mdp.num_states() == 126);
  CHECK(model.learned.mdp.num_nonzeros() == Approx(7741).epsilon(0.04));
  const FlightResult f = fly(task, solve_policy(model.learned.mdp), 100, 200, 3);
  INFO("reached " << f.reached_upright << "/100, median " << f.median_time_to_upright);
  CHECK(f.reached_upright == 100);
  // Notes: median time to |θ| < 0.1 of 3.25–3.75 s over three seeds (20 runs each); a
  // policy that merely drifts upright would take far longer than 6 s.
  CHECK(f.median_time_to_upright < 6.0);
  CHECK(f.median_time_to_upright > 1.5);  // physically: at least one and a half swings
}

TEST_CASE("balance from random-force trajectories needs the pessimistic default",
          "[problems][pendulum][slow]") {
  // Notes §5: with 1000 random-force episodes (5.7k transitions) the pessimistic rule
  // (unknown → FAIL) balanced 99/100 for 10 s, an optimistic self-loop 1/100.
  const PendulumTask task = PendulumTask::balance();
  PendulumModelOptions mo;
  mo.episodes = 1000;
  mo.seed = 4;
  const PendulumModel model = learn_pendulum_model_trajectories(task, mo);
  CHECK(model.simulator_transitions > 3000);
  CHECK(model.simulator_transitions < 10000);
  CHECK(model.learned.unvisited_rows > 0);
  const FlightResult pess = fly(task, solve_policy(model.learned.mdp), 100, 100, 5);
  // The same counts, with the optimistic rule instead.
  mdp::ModelLearner L(task.model_space());
  for (std::int64_t e = 0; e < mo.episodes; ++e) {
    mdp::Rng rng(mo.seed, mo.stream_offset + static_cast<std::uint64_t>(e));
    PendulumState x = task.sample_start(rng);
    mdp::StateIndex s = task.cell_of(x);
    for (int t = 0; t < task.episode_steps; ++t) {
      const auto a = static_cast<int>(rng.below(5));
      x = task.simulator.step(x, task.forces[static_cast<std::size_t>(a)], rng);
      const auto next = task.model_cell_of(x);
      L.observe(s, a, task.reward(x, next), next);
      if (next == task.fail_state()) break;
      s = next;
    }
  }
  REQUIRE(L.transitions() == model.simulator_transitions);
  const auto opt_model = L.build(mdp::UnvisitedPolicy::optimistic(0.0));
  const FlightResult opt = fly(task, solve_policy(opt_model.mdp), 100, 100, 5);
  INFO("pessimistic " << pess.successes << "/100, optimistic " << opt.successes << "/100");
  CHECK(pess.successes >= 85);
  CHECK(opt.successes <= 30);
}

TEST_CASE("the learned pendulum model does not depend on the thread count",
          "[problems][pendulum]") {
  PendulumTask task = PendulumTask::balance();
  task.angle_cells = 15;
  task.velocity_cells = 7;
  auto build = [&](int threads) {
    const int before = omp_get_max_threads();
    omp_set_num_threads(threads);
    PendulumModelOptions mo;
    mo.samples = 50;
    auto m = learn_pendulum_model_uniform(task, mo);
    const auto f = fly(task, solve_policy(m.learned.mdp), 40, 200, 9);
    omp_set_num_threads(before);
    return std::make_pair(m.learned.mdp.data(), f.steps_up);
  };
  const auto [a, fa] = build(1);
  const auto [b, fb] = build(2);
  CHECK(a.next_state == b.next_state);
  CHECK(a.probability == b.probability);
  CHECK(a.reward == b.reward);
  CHECK(fa == fb);
}

TEST_CASE("pendulum problems are registered with the learned model", "[problems][pendulum]") {
  const auto b = make_problem("pendulum-balance:samples=2,angle_cells=7,velocity_cells=5");
  CHECK(b.mdp.num_states() == 7 * 5 + 1);
  CHECK(b.mdp.num_rows() == 7 * 5 * 5);
  CHECK(b.mdp.discount() == 0.99);
  CHECK(b.mdp.state_name(35) == "FAIL");
  const auto s = make_problem("pendulum-swingup:samples=3,forces=-50/0/50");
  CHECK(s.mdp.num_states() == 126);
  CHECK(s.mdp.num_actions() == 3);
  CHECK(s.mdp.action_names() == std::vector<std::string>{"F-50", "F0", "F50"});
  CHECK_THROWS_AS(make_problem("pendulum-balance:forces=a/b"), mdp::InvalidArgument);
  CHECK_THROWS_AS(make_problem("pendulum-balance:angle_cells=8"), mdp::InvalidArgument);
  CHECK_THROWS_AS(make_problem("pendulum-balance:reward=none"), mdp::InvalidArgument);
  // The same spec gives the same model; another seed a different one.
  const auto b2 = make_problem("pendulum-balance:samples=2,angle_cells=7,velocity_cells=5");
  CHECK(b2.mdp.data().probability == b.mdp.data().probability);
  const auto b3 = make_problem("pendulum-balance:samples=2,angle_cells=7,velocity_cells=5,seed=2");
  CHECK(b3.mdp.data().probability != b.mdp.data().probability);
}

TEST_CASE("NLopt recovers the pendulum plant from ten seconds of noisy data",
          "[problems][pendulum][sysid]") {
  // 2 trajectories × 5 s at 0.1 s (100 transitions), sensor noise 0.01 rad / 0.05 rad/s and
  // the actuator's U(−10, 10) N unseen by the fit; start (1, 4, 1) vs truth (2, 8, 0.5).
  // Notes §5 for this design over 10 data sets: median relative error 5.8 / 2.4 / 0.6 % for
  // m / M / l, max 12 / 6.1 / 1.9 %. We check 10 seeds: medians within 8 / 4 / 1.5 %, and each
  // estimate within 4 of its own Gauss–Newton standard errors (a 4σ event has probability
  // ~6e-5 per estimate if the error model holds, ~2e-3 over the 30 here).
  const PendulumSimulator truth;
  std::vector<double> em, eM, el;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    PendulumRecordingOptions ro;
    ro.seed = seed;
    const auto data = record_pendulum_data(truth, ro);
    const PendulumFit f = fit_pendulum_plant(data, truth);
    CHECK(f.transitions == 100);
    CHECK(f.seconds_of_data == Approx(10.0));
    em.push_back(relative_error(f.plant.m, 2.0));
    eM.push_back(relative_error(f.plant.M, 8.0));
    el.push_back(relative_error(f.plant.l, 0.5));
    INFO("seed " << seed << ": m " << f.plant.m << " ± " << f.fit.standard_errors[0] << ", M "
                 << f.plant.M << " ± " << f.fit.standard_errors[1] << ", l " << f.plant.l << " ± "
                 << f.fit.standard_errors[2]);
    CHECK(std::abs(f.plant.m - 2.0) < 4 * f.fit.standard_errors[0]);
    CHECK(std::abs(f.plant.M - 8.0) < 4 * f.fit.standard_errors[1]);
    CHECK(std::abs(f.plant.l - 0.5) < 4 * f.fit.standard_errors[2]);
    CHECK(f.fit.evaluations < 1000);
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return 0.5 * (v[4] + v[5]);
  };
  CHECK(median(em) < 0.08);
  CHECK(median(eM) < 0.04);
  CHECK(median(el) < 0.015);
}

TEST_CASE("NLopt recovers the pendulum plant exactly from noise-free data",
          "[problems][pendulum][sysid]") {
  PendulumSimulator truth;
  truth.noise = 0.0;
  truth.plant = {9.8, 1.3, 5.0, 0.7};
  PendulumRecordingOptions ro;
  ro.sigma_theta = ro.sigma_omega = 0.0;
  ro.trajectories = 1;
  ro.seconds = 3.0;
  const auto data = record_pendulum_data(truth, ro);
  const PendulumFit f = fit_pendulum_plant(data, truth);
  CHECK(f.plant.m == Approx(1.3).epsilon(1e-5));
  CHECK(f.plant.M == Approx(5.0).epsilon(1e-5));
  CHECK(f.plant.l == Approx(0.7).epsilon(1e-6));
}

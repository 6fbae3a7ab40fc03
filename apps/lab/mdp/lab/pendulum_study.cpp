#include "mdp/lab/pendulum_study.hpp"

#include <cmath>

#include "mdp/model/error.hpp"
#include "mdp/solve/solver.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::lab {

using namespace mdp::problems;

namespace {

// Stream blocks: every stage draws from its own range of streams of the one seed.
constexpr std::uint64_t kModelStreams = 0;
constexpr std::uint64_t kRecordingStreams = 2'000'000'000;

Solution solve_model(const Mdp& m, SolveMethod method, double epsilon,
                     const StageObserver& observer) {
  SolveOptions so;
  so.epsilon = epsilon;
  so.record_trace = false;
  if (observer)
    so.observer = [&](const IterationRecord& r) { return observer("solve", r.iteration, 0); };
  return solve(m, method, so);
}

}  // namespace

std::string to_string(PendulumModelSource s) {
  switch (s) {
    case PendulumModelSource::counts:
      return "counts";
    case PendulumModelSource::trajectories:
      return "trajectories";
    case PendulumModelSource::fitted:
      return "fitted";
  }
  return "?";
}

PendulumModelSource parse_model_source(const std::string& name) {
  if (name == "counts") return PendulumModelSource::counts;
  if (name == "trajectories") return PendulumModelSource::trajectories;
  if (name == "fitted") return PendulumModelSource::fitted;
  throw InvalidArgument("unknown model source '" + name +
                        "' (choices: counts, trajectories, fitted)");
}

PendulumStudyResult run_pendulum_study(const PendulumStudyOptions& o) {
  o.task.validate();
  const bool balance = o.task.kind == PendulumTaskKind::balance;
  PendulumStudyResult res;
  res.task = o.task;
  res.source = o.source;
  res.seed = o.seed;
  ModelBasedResult& mb = res.model;
  mb.true_plant = o.task.simulator.plant;
  auto stage = [&](const char* name) -> WorkObserver {
    if (!o.observer) return {};
    return
        [&o, name](std::int64_t done, std::int64_t total) { return o.observer(name, done, total); };
  };

  // 1. The model.
  PendulumModelOptions mo;
  mo.samples = o.samples > 0 ? o.samples : (balance ? 30 : 200);
  mo.episodes = o.episodes;
  mo.seed = o.seed;
  mo.stream_offset = kModelStreams;
  Stopwatch clock;
  PendulumModel model = [&] {
    switch (o.source) {
      case PendulumModelSource::counts:
        mo.observer = stage("sampling the model");
        return learn_pendulum_model_uniform(o.task, mo);
      case PendulumModelSource::trajectories:
        mo.observer = stage("recording episodes");
        return learn_pendulum_model_trajectories(o.task, mo);
      case PendulumModelSource::fitted: {
        PendulumRecordingOptions ro = o.recording;
        ro.seed = o.seed;
        ro.stream_offset = kRecordingStreams;
        const auto data = record_pendulum_data(o.task.simulator, ro);
        PendulumFit fit = fit_pendulum_plant(data, o.task.simulator, o.fit);
        mb.transitions_sampled = fit.transitions;
        PendulumTask fitted = o.task;
        fitted.simulator.plant = fit.plant;
        mb.fit = std::move(fit);
        mo.observer = stage("sampling the fitted model");
        return learn_pendulum_model_uniform(fitted, mo);
      }
    }
    throw InvalidArgument("unknown model source");
  }();
  mb.sample_seconds = clock.seconds();
  const Mdp& m = model.learned.mdp;
  mb.design = model.design;
  mb.states = m.num_states();
  mb.actions = m.num_actions();
  mb.rows = m.num_rows();
  mb.nonzeros = m.num_nonzeros();
  mb.unvisited_rows = model.learned.unvisited_rows;
  mb.min_row_samples = model.learned.min_row_samples;
  mb.max_row_samples = model.learned.max_row_samples;
  if (o.source == PendulumModelSource::fitted)
    mb.model_transitions = model.simulator_transitions;
  else
    mb.transitions_sampled = model.simulator_transitions;
  if (model.partial) {
    res.partial = true;
    return res;
  }

  // 2. The exact solve.
  mb.solution = solve_model(m, o.method, o.epsilon, o.observer);
  if (mb.solution.partial) {
    res.partial = true;
    return res;
  }

  // 3. Fly the greedy policy on the true simulator.
  FlightOptions fo;
  fo.flights = o.flights;
  fo.steps = o.flight_steps > 0 ? o.flight_steps : o.task.episode_steps;
  fo.seed = o.seed;
  fo.stream_offset = kFlightStreams;
  fo.observer = stage("flying the policy");
  mb.flight = fly_policy(o.task, cell_policy(m, mb.solution.policy), fo);
  if (mb.flight.partial) {
    res.partial = true;
    return res;
  }

  // 4. Q(λ) on the simulator directly, scored on the same flights.
  if (o.run_q_lambda) {
    QLambdaOptions qo = o.q_lambda;
    qo.seed = o.seed;
    qo.final_flights = o.flights;
    qo.final_steps = fo.steps;
    // Swing-up: "the same success" is the model-based policy's median time to upright.
    if (!balance)
      qo.target_median_time =
          std::isfinite(mb.flight.median_time_to_upright) ? mb.flight.median_time_to_upright : -1.0;
    if (o.q_learners < 1) throw InvalidArgument("Q(lambda) needs at least one learner");
    // Learners run one after another (each one's scoring flights are parallel already).
    for (int i = 0; i < o.q_learners; ++i) {
      qo.learner = static_cast<std::uint64_t>(i);
      const std::int64_t budget = qo.max_episodes;
      WorkObserver obs;
      if (o.observer)
        obs = [&o, i, budget, n = o.q_learners](std::int64_t done, std::int64_t) {
          return o.observer(n > 1 ? "Q(lambda) learners" : "Q(lambda) episodes", i * budget + done,
                            n * budget);
        };
      res.q_lambda.push_back(train_q_lambda(o.task, qo, obs));
      if (res.q_lambda.back().partial) {
        res.partial = true;
        break;
      }
    }
  }
  return res;
}

}  // namespace mdp::lab

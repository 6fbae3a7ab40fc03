// The pendulum section of `mdplab tour`: learned models of increasing N against Q(λ), every
// policy flown on the true noisy simulator. The numbers come from run_pendulum_study; the
// sentences are written from them, so they stay true for another seed.

#include "mdp/lab/tour_pendulum.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "mdp/lab/format.hpp"
#include "mdp/lab/pendulum_report.hpp"
#include "mdp/solve/solver.hpp"

namespace mdp::lab {

namespace {

using mdp::lab::PendulumStudyResult;
using mdp::lab::QLambdaResult;
using mdp::problems::FlightResult;

// The defaults of `mdplab pendulum`, so that "go deeper" names only the flags that differ.
constexpr std::int64_t kCliSamples = 30;
constexpr int kCliFlights = 100;
constexpr std::int64_t kCliQEpisodes = 3000;

constexpr const char* kTitle = "The pendulum on a cart: learning the model";
// LSPI (JMLR 2003, §9.1) made this cart-pole of Wang, Tanaka & Griffin (1996) a benchmark.
constexpr const char* kSource = "Lagoudakis & Parr 2003";

std::string thousands(std::int64_t n) {
  std::string s = std::to_string(n), out;
  const int lead = static_cast<int>(s.size()) % 3;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (i && (static_cast<int>(i) - lead) % 3 == 0) out += ',';
    out += s[i];
  }
  return out;
}

std::string pct(double x) {
  return fmt::format("{:.0f}%", 100.0 * x);
}

double flight_seconds(const FlightResult& f) {
  return f.steps * f.seconds_per_step;
}

// Mean |θ| over the last 10 s is taken over the flights that stayed up; none: no number.
std::string theta_text(const FlightResult& f) {
  return f.successes > 0 ? fmt::format("{:.3f} rad", f.mean_abs_theta_last_10s) : "—";
}

std::string ms_text(double seconds) {
  const double ms = 1000.0 * seconds;
  return ms < 0.1 ? "< 0.1" : ms < 10 ? num(ms, 2) : fmt::format("{:.0f}", ms);
}

// The finished studies (a study interrupted before its flights has no policy to report).
std::vector<const PendulumStudyResult*> flown(const TourPendulum& p) {
  std::vector<const PendulumStudyResult*> out;
  for (const auto& s : p.studies)
    if (s.model.flight.flights > 0) out.push_back(&s);
  return out;
}

const std::vector<QLambdaResult>& q_runs(const TourPendulum& p) {
  static const std::vector<QLambdaResult> none;
  return p.studies.empty() ? none : p.studies.back().q_lambda;
}

std::string exact_text(const TourPendulum& p) {
  const auto f = flown(p);
  if (f.empty()) return "";
  const auto& sol = f.back()->model.solution;
  return fmt::format(
      "Each learned model is solved exactly by {}: for N = {}, {} iterations to a certified "
      "error bound of {} (below ε = {}), in {} ms.",
      mdp::describe_method(sol.method), p.samples[static_cast<std::size_t>(f.size() - 1)],
      sol.iterations, num(sol.error_bound, 2), num(p.options.epsilon, 2), ms_text(sol.seconds));
}

std::string about_text(const mdp::problems::PendulumTask& t) {
  std::string forces;
  for (std::size_t i = 0; i < t.forces.size(); ++i)
    forces += (i == 0 ? "" : i + 1 == t.forces.size() ? " or " : ", ") + num(t.forces[i]);
  return fmt::format(
      "Keep a pole upright on a cart by pushing with {} N while the actuator adds up to ±{} N "
      "of noise. There is no P to read here, only a simulator of the continuous plant (θ, ω; "
      "RK4, dt = {} s). mdplab learns a tabular model from it — in each of the {} × {} cells of "
      "(θ, ω) it draws N states, applies each force for one step and counts where they land — "
      "solves that model exactly, and flies its greedy policy on the true simulator.",
      forces, num(t.simulator.noise), num(t.simulator.dt), t.angle_cells, t.velocity_cells);
}

std::vector<std::string> findings(const TourPendulum& p) {
  std::vector<std::string> out;
  const auto f = flown(p);
  if (f.empty()) return out;
  const auto& first = f.front()->model;
  const auto& last = f.back()->model;
  const std::int64_t n0 = p.samples.front(), n1 = p.samples[f.size() - 1];
  bool all_up = true;
  for (const auto* s : f) all_up &= s->model.flight.successes == s->model.flight.flights;
  std::string a = fmt::format(
      "With N = {} sample{} per cell and force — {} simulator transitions — the exactly solved "
      "model keeps the pole up in {} of {} flights{}.",
      n0, n0 == 1 ? "" : "s", thousands(first.transitions_sampled), first.flight.successes,
      first.flight.flights, all_up && f.size() > 1 ? ", and so does every larger model" : "");
  if (f.size() > 1 && first.flight.successes > 0 && last.flight.successes > 0) {
    const double t0 = first.flight.mean_abs_theta_last_10s,
                 t1 = last.flight.mean_abs_theta_last_10s;
    a += t1 < t0 ? fmt::format(
                       " More samples bring P̂ closer to the plant and the balance tightens: "
                       "mean |θ| over the last 10 s falls from {:.3f} rad (N = {}) to {:.3f} rad "
                       "(N = {}).",
                       t0, n0, t1, n1)
                 : fmt::format(
                       " Mean |θ| over the last 10 s: {:.3f} rad (N = {}), {:.3f} rad (N = {}).",
                       t0, n0, t1, n1);
  }
  out.push_back(a);

  const auto& q = q_runs(p);
  if (q.empty()) return out;
  const auto sum = mdp::lab::summarize(q);
  const double target = p.options.q_lambda.target_success;
  // How long learner 1's greedy policy failed every check flight.
  std::int64_t zero_until = 0;
  for (const auto& c : q.front().curve) {
    if (c.success > 0.0) break;
    zero_until = c.episodes;
  }
  std::string b = "Q(λ) sees only the cells and rewards of the flights it makes";
  if (zero_until > 0)
    b += fmt::format(
        ", and it starts from Q = 0, optimistic when every reward is ≤ 0, so it explores: "
        "{} greedy policy fell in every check flight for the first {} episodes",
        p.options.q_learners > 1 ? "learner 1's" : "its", zero_until);
  b += ". ";
  if (sum.partial) {
    b += fmt::format(
        "It was interrupted after {} episodes ({} training transitions) of learner {} of {}, "
        "with {} learner{} at the bar of {} so far.",
        q.back().episodes, thousands(q.back().transitions), q.size(), p.options.q_learners,
        sum.reached, sum.reached == 1 ? "" : "s", pct(target));
  } else if (sum.reached > 0) {
    b += fmt::format(
        "{} of {} learner{} reached the bar of {} after a median of {} training transitions "
        "({} episodes; its quick checks flew another {} in all)",
        sum.reached, sum.learners, sum.learners == 1 ? "" : "s", pct(target),
        thousands(std::llround(sum.transitions_to_target)), num(sum.episodes_to_target),
        thousands(sum.evaluation_transitions));
    // The cheapest model that did at least as well, on the same flights.
    const mdp::lab::ModelBasedResult* cheapest = nullptr;
    std::int64_t cheapest_n = 0;
    for (std::size_t i = 0; i < f.size() && !cheapest; ++i)
      if (f[i]->model.flight.success_rate >= target)
        cheapest = &f[i]->model, cheapest_n = p.samples[i];
    if (cheapest) {
      const double ratio =
          sum.transitions_to_target / static_cast<double>(cheapest->transitions_sampled);
      b += ratio >= 1.0 ? fmt::format(": {:.1f} times the {} of the N = {} model", ratio,
                                      thousands(cheapest->transitions_sampled), cheapest_n)
                        : fmt::format(", fewer than the {} of the N = {} model",
                                      thousands(cheapest->transitions_sampled), cheapest_n);
    }
    b += ".";
    if (std::isfinite(sum.mean_abs_theta_last_10s) && last.flight.successes > 0 &&
        sum.mean_abs_theta_last_10s > last.flight.mean_abs_theta_last_10s)
      b += fmt::format(
          " It stops as soon as it clears the bar, with a policy that is good enough rather "
          "than tight: mean |θ| {:.3f} rad against the N = {} model's {:.3f} rad.",
          sum.mean_abs_theta_last_10s, n1, last.flight.mean_abs_theta_last_10s);
  } else {
    b += fmt::format(
        "Within its budget of {} episodes ({} training transitions{}) {} the bar of {}; at the "
        "end its greedy policy stays up in {} of the flights{}.",
        p.options.q_lambda.max_episodes, thousands(std::llround(sum.transitions)),
        sum.learners > 1 ? ", median" : "",
        sum.learners > 1 ? "no learner reached" : "it did not reach", pct(target),
        std::isfinite(sum.success_rate) ? pct(sum.success_rate) : "none",
        sum.learners > 1 ? " (median)" : "");
  }
  out.push_back(b);
  return out;
}

std::vector<std::string> deeper(const TourPendulum& p,
                                const std::function<bool(const std::string&)>& has_command) {
  const auto& o = p.options;
  std::string c = fmt::format("mdplab pendulum --seed {}", o.seed);
  const std::int64_t n = p.samples.back();
  if (n != kCliSamples) c += fmt::format(" --samples {}", n);
  if (o.flights != kCliFlights) c += fmt::format(" --flights {}", o.flights);
  if (o.flight_steps > 0)
    c += fmt::format(" --seconds {}", num(o.flight_steps * o.task.simulator.dt));
  if (o.q_lambda.max_episodes != kCliQEpisodes)
    c += fmt::format(" --q-episodes {}", o.q_lambda.max_episodes);
  if (o.q_learners != 1) c += fmt::format(" --q-learners {}", o.q_learners);
  std::vector<std::string> out{c, "mdplab pendulum --task swingup",
                               "mdplab pendulum --model fitted"};
  if (has_command("walkthrough")) out.push_back("mdplab walkthrough learned-model");
  return out;
}

}  // namespace

TourPendulum run_tour_pendulum(const TourPendulumSettings& settings,
                               const mdp::lab::StageObserver& observer,
                               const std::function<bool(const std::string&)>& has_command) {
  TourPendulum p;
  auto& o = p.options;
  o.task = mdp::problems::PendulumTask::balance();
  o.source = mdp::lab::PendulumModelSource::counts;
  o.seed = settings.seed;
  o.method = "vi";
  o.epsilon = 1e-6;
  // The quick check of Q(λ)'s greedy policy, stated here because the text reports it (these
  // are run_pendulum_study's balance defaults, so `mdplab pendulum` flies the same checks).
  o.q_lambda.check_flights = 100;
  o.q_lambda.check_steps = 100;
  if (settings.quick) {
    // Enough to exercise every part in well under a second: short flights, a short budget.
    p.samples = {1, 3};
    o.flights = 20;
    o.flight_steps = 300;
    o.q_lambda.max_episodes = 200;
    o.q_learners = 1;
  } else {
    // N = 1 … 30: from one sample per (cell, force) to the notes' default. Three Q(λ) learners
    // show the spread of a model-free run; each takes ~2 s on one core.
    p.samples = {1, 3, 10, 30};
    o.flights = 100;
    o.flight_steps = 0;  // the task's 3000 steps = 300 s, L&P's success criterion
    o.q_lambda.max_episodes = 3000;
    o.q_learners = 3;
  }
  for (std::size_t i = 0; i < p.samples.size() && !p.partial; ++i) {
    auto so = o;
    so.samples = p.samples[i];
    so.run_q_lambda = i + 1 == p.samples.size();  // Q(λ) once, beside the last model
    so.observer = [&, i](const std::string& stage, std::int64_t done, std::int64_t total) {
      return !observer || observer(fmt::format("N = {}: {}", p.samples[i], stage), done, total);
    };
    p.studies.push_back(mdp::lab::run_pendulum_study(so));
    p.partial = p.studies.back().partial;
  }
  p.findings = findings(p);
  p.deeper = deeper(p, has_command);
  return p;
}

std::string tour_pendulum_text(const TourPendulum& p, std::size_t index, const Style& style) {
  const auto& t = p.options.task;
  const std::string title = kTitle, source = kSource;
  const std::string head = fmt::format("{} · {}", index + 1, title);
  std::string o = "\n" + style.heading(head) + "  " + style.dim("(" + source + ")") + "\n";
  o += style.dim(style.rule(display_width(head) + 4 + display_width(source), false)) + "\n";
  o += wrap(about_text(t));
  const auto f = flown(p);
  if (f.empty()) {
    o += "\nINTERRUPTED before the first model was flown.\n";
    return o;
  }
  const auto& m0 = f.front()->model;
  o += wrap(fmt::format(
      "{} states ({} cells and FAIL, past horizontal), {} actions, {} state–action rows, "
      "discount {}.",
      m0.states, m0.states - 1, m0.actions, m0.rows, num(t.gamma, 6)));
  o += "\n" + wrap(exact_text(p)) + "\n";

  const auto& flight = m0.flight;
  const std::string up = fmt::format("stayed up {} s", num(flight_seconds(flight)));
  o += wrap(fmt::format(
      "Every policy flies the same {} flights on the true noisy simulator, from θ, ω ~ U(−{}, {}), "
      "for {} s each; seed {}:",
      flight.flights, num(t.start_half_width), num(t.start_half_width), num(flight_seconds(flight)),
      p.options.seed));
  std::vector<std::vector<std::string>> rows{
      {"approach", "simulator transitions", "exact solve", up, "mean |θ|, last 10 s"}};
  for (std::size_t i = 0; i < f.size(); ++i) {
    const auto& mb = f[i]->model;
    rows.push_back(
        {fmt::format("model, N = {}", p.samples[i]), thousands(mb.transitions_sampled),
         fmt::format("{} it., bound {}", mb.solution.iterations, num(mb.solution.error_bound, 2)),
         fmt::format("{}/{}", mb.flight.successes, mb.flight.flights), theta_text(mb.flight)});
  }
  const auto& q = q_runs(p);
  for (std::size_t i = 0; i < q.size(); ++i) {
    const auto& r = q[i];
    const bool done = r.flight.flights > 0;
    rows.push_back({p.options.q_learners > 1 ? fmt::format("Q(λ), learner {}", i + 1) : "Q(λ)",
                    fmt::format("{} in {} episodes", thousands(r.transitions), r.episodes), "—",
                    done ? fmt::format("{}/{}", r.flight.successes, r.flight.flights) : "—",
                    done ? theta_text(r.flight) : "—"});
  }
  o += "\n" + indent_block(table(rows));
  if (!q.empty()) {
    const auto& qo = p.options.q_lambda;
    const int check_every = qo.check_every;
    o += "\n" + wrap(fmt::format(
                    "Q(λ): Watkins's, λ = {}, α = {}, ε-greedy with ε = {}, Q0 = {}, trained on "
                    "the simulator until its greedy policy stays up in {} of the flights or for "
                    "{} episodes. Every {} episodes a quick check flies it {} times for {} s:",
                    num(qo.lambda), num(qo.alpha), num(qo.epsilon), num(qo.initial_value),
                    pct(qo.target_success), qo.max_episodes, check_every, qo.check_flights,
                    num(qo.check_steps * t.simulator.dt)));
    // Rows at round episode counts, a handful of them, up to the longest run.
    std::int64_t longest = 0;
    for (const auto& r : q) longest = std::max(longest, r.episodes);
    const std::int64_t step = std::max<std::int64_t>(
        check_every, (longest / 8 + check_every - 1) / check_every * check_every);
    std::vector<std::string> header{"episodes"};
    for (std::size_t i = 0; i < q.size(); ++i)
      header.push_back(q.size() > 1 ? fmt::format("learner {}", i + 1) : "Q(λ) stays up");
    std::vector<std::vector<std::string>> curve{header};
    for (std::int64_t e = step; e <= longest; e += step) {
      std::vector<std::string> row{std::to_string(e)};
      for (const auto& r : q) {
        std::string cell = "";
        for (const auto& c : r.curve)
          if (c.episodes == e) cell = pct(c.success);
        if (cell.empty()) cell = r.reached && r.episodes_to_target < e ? "reached" : "—";
        row.push_back(cell);
      }
      curve.push_back(row);
    }
    o += indent_block(table(curve));
    bool any_reached = false;
    for (const auto& r : q) any_reached |= r.reached && r.episodes_to_target < longest;
    if (any_reached)
      o += indent_block(style.dim("reached: the learner met the bar there and stopped training"));
  }
  if (p.partial) o += "\nINTERRUPTED (partial): the rows above are what finished.\n";
  o += "\n";
  for (const auto& s : p.findings) o += wrap(s) + "\n";
  o += style.dim("Go deeper:") + "\n";
  for (const auto& c : p.deeper) o += "  " + c + "\n";
  return o;
}

nlohmann::json tour_pendulum_json(const TourPendulum& p) {
  nlohmann::json j;
  j["id"] = "pendulum";
  j["title"] = kTitle;
  j["source"] = kSource;
  j["about"] = about_text(p.options.task);
  j["exact"] = exact_text(p);
  j["epsilon"] = p.options.epsilon;
  j["partial"] = p.partial;
  j["findings"] = p.findings;
  j["deeper"] = p.deeper;
  nlohmann::json models = nlohmann::json::array();
  for (std::size_t i = 0; i < p.studies.size(); ++i) {
    nlohmann::json m = pendulum_result_json(p.studies[i]);
    m["samples"] = p.samples[i];
    models.push_back(std::move(m));
  }
  j["models"] = models;
  const auto& qo = p.options.q_lambda;
  j["q_lambda_settings"] = {{"learners", p.options.q_learners},
                            {"alpha", qo.alpha},
                            {"lambda", qo.lambda},
                            {"epsilon", qo.epsilon},
                            {"initial_value", qo.initial_value},
                            {"target_success", qo.target_success},
                            {"max_episodes", qo.max_episodes},
                            {"check_every", qo.check_every}};
  return j;
}

}  // namespace mdp::lab

#include "mdp/solve/ssp.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <unordered_set>

#include "mdp/model/error.hpp"
#include "mdp/solve/end_components.hpp"
#include "mdp/solve/gauss_seidel.hpp"
#include "mdp/solve/linear_programming.hpp"
#include "mdp/solve/modified_policy_iteration.hpp"
#include "mdp/solve/policy_iteration.hpp"
#include "mdp/solve/value_iteration.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp {

namespace {

constexpr double kUnit = std::numeric_limits<double>::epsilon() / 2;

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// The end-component analysis has shown that every cycle loses reward on average, so from a
// state that cannot terminate every policy's total reward is −∞.
[[noreturn]] void cannot_terminate(const Mdp& m, StateIndex s) {
  std::string why = "with discount 1, state '" + m.state_name(s) +
                    "' can never reach a terminal state, whatever the actions";
  if (m.num_terminal_states() == 0) why += " (the model has no terminal state)";
  if (m.sense() == Sense::cost)
    why += ", so every policy pays cost forever from there and its total cost is infinite";
  else
    why += ", so every policy loses reward forever from there and its total reward is -infinity";
  throw SolverError(why + "; use a discount below 1, or give the model a way to terminate");
}

std::string component_name(const Mdp& m, const EndComponent& c) {
  std::string name = "{";
  const std::size_t shown = std::min<std::size_t>(c.states.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) name += (i ? ", " : "") + m.state_name(c.states[i]);
  if (c.states.size() > shown) name += ", ... (" + std::to_string(c.states.size()) + " states)";
  return name + "}";
}

}  // namespace

// ---- TotalRewardModel ---------------------------------------------------------------------

TotalRewardModel::TotalRewardModel(const Mdp& m) : original_(&m) {
  if (m.discount() != 1.0)
    throw InvalidArgument("the total-reward analysis is for models with discount 1");
  collapse();
  check_cycles();
  TerminationSearch t = search_termination(model());
  if (t.stuck >= 0) cannot_terminate(model(), t.stuck);
  proper_ = std::move(t.policy);
}

void TotalRewardModel::collapse() {
  const Mdp& m = *original_;
  const StateIndex S = m.num_states();
  const RowIndex R = m.num_rows();
  const auto r = m.expected_rewards();
  // Rewards are compared with zero exactly: a component whose rewards are merely tiny is not
  // one where staying is free, and the reductions below must not change any value.
  std::vector<char> zero(static_cast<std::size_t>(R), 0);
  for (RowIndex k = 0; k < R; ++k) zero[k] = r[k] == 0.0;
  components_ = maximal_end_components(m, std::move(zero));
  if (components_.empty()) return;

  component_of_.assign(static_cast<std::size_t>(S), -1);
  std::vector<char> internal(static_cast<std::size_t>(R), 0);
  for (std::size_t c = 0; c < components_.size(); ++c) {
    for (StateIndex s : components_[c].states) component_of_[s] = static_cast<int>(c);
    for (RowIndex k : components_[c].rows) internal[k] = 1;
  }
  MdpData d;
  d.discount = 1.0;
  d.sense = m.sense();
  d.name = m.name() + " (zero-reward end components collapsed)";
  std::unordered_set<std::string> taken(m.state_names().begin(), m.state_names().end());
  auto unique = [&](std::string name) {
    while (!taken.insert(name).second) name += "'";
    return name;
  };
  to_reduced_.assign(static_cast<std::size_t>(S), -1);
  std::vector<StateIndex> component_state(components_.size(), -1);
  std::vector<std::vector<RowIndex>> origin_rows;  // per reduced state
  for (StateIndex s = 0; s < S; ++s) {
    const int c = component_of_[s];
    if (c < 0) {
      to_reduced_[s] = static_cast<StateIndex>(d.state_names.size());
      d.state_names.push_back(m.state_name(s));
      std::vector<RowIndex> rows;
      for (RowIndex k = m.row_begin(s); k < m.row_end(s); ++k) rows.push_back(k);
      origin_rows.push_back(std::move(rows));
    } else if (component_state[c] < 0) {
      component_state[c] = static_cast<StateIndex>(d.state_names.size());
      d.state_names.push_back(unique(component_name(m, components_[c])));
      std::vector<RowIndex> rows;
      for (StateIndex x : components_[c].states)
        for (RowIndex k = m.row_begin(x); k < m.row_end(x); ++k)
          if (!internal[k]) rows.push_back(k);
      rows.push_back(kNoRow);  // "stay": remain in the component forever at reward 0
      origin_rows.push_back(std::move(rows));
    }
  }
  for (StateIndex s = 0; s < S; ++s)
    if (component_of_[s] >= 0) to_reduced_[s] = component_state[component_of_[s]];
  const auto stop = static_cast<StateIndex>(d.state_names.size());
  d.state_names.push_back(unique("(stop)"));
  origin_rows.emplace_back();

  // Actions: an uncollapsed state keeps its own action names; a component's rows are named
  // "state/action" after their origin, and "stay".
  d.action_names = m.action_names();
  std::unordered_set<std::string> action_taken(d.action_names.begin(), d.action_names.end());
  auto new_action = [&](std::string name) {
    while (!action_taken.insert(name).second) name += "'";
    d.action_names.push_back(std::move(name));
    return static_cast<ActionIndex>(d.action_names.size() - 1);
  };
  ActionIndex stay_action = -1;
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  const auto rew = m.rewards();
  d.state_rows.push_back(0);
  d.row_nonzeros.push_back(0);
  std::vector<std::pair<StateIndex, std::pair<double, double>>> succ;
  for (std::size_t rsx = 0; rsx < origin_rows.size(); ++rsx) {
    for (RowIndex k : origin_rows[rsx]) {
      row_origin_.push_back(k);
      if (k == kNoRow) {
        if (stay_action < 0) stay_action = new_action("stay");
        d.row_action.push_back(stay_action);
        d.next_state.push_back(stop);
        d.probability.push_back(1.0);
        d.reward.push_back(0.0);
        d.row_nonzeros.push_back(static_cast<NonzeroIndex>(d.next_state.size()));
        continue;
      }
      const StateIndex from = m.row_state(k);
      if (component_of_[from] < 0)
        d.row_action.push_back(m.row_action(k));
      else
        d.row_action.push_back(new_action(m.state_name(from) + "/" + m.row_action_name(k)));
      // Successors mapped to the reduced states; those that merge (several states of one
      // component) add their probabilities and keep the expected reward: R = Σ pR / Σ p.
      succ.clear();
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
        succ.push_back({to_reduced_[next[j]], {prob[j], prob[j] * rew[j]}});
      std::sort(succ.begin(), succ.end(),
                [](const auto& a, const auto& b) { return a.first < b.first; });
      for (std::size_t i = 0; i < succ.size();) {
        double p = 0.0, pr = 0.0;
        std::size_t e = i;
        for (; e < succ.size() && succ[e].first == succ[i].first; ++e) {
          p += succ[e].second.first;
          pr += succ[e].second.second;
        }
        d.next_state.push_back(succ[i].first);
        d.probability.push_back(p);
        d.reward.push_back(p > 0.0 ? pr / p : 0.0);
        i = e;
      }
      d.row_nonzeros.push_back(static_cast<NonzeroIndex>(d.next_state.size()));
    }
    d.state_rows.push_back(static_cast<RowIndex>(d.row_action.size()));
  }
  reduced_.emplace(std::move(d), 1e-6);
}

void TotalRewardModel::check_cycles() const {
  const Mdp& r = model();
  const auto er = r.expected_rewards();
  std::vector<char> all(static_cast<std::size_t>(r.num_rows()), 1);
  const auto mecs = maximal_end_components(r, std::move(all));
  const auto next = r.next_states();
  const auto prob = r.probabilities();
  std::vector<int> local(static_cast<std::size_t>(r.num_states()), -1);
  for (const EndComponent& c : mecs) {
    bool positive = false;
    for (RowIndex k : c.rows) positive = positive || er[k] > 0.0;
    // With only non-positive internal rewards, a cycle of average 0 would use only zero-reward
    // rows, i.e. form a zero-reward end component — and those were all collapsed (the
    // collapsed ones were maximal, so no new one can form). So the average is negative.
    if (!positive) continue;

    // Bracket the best average reward g* of staying in c (c is communicating under its
    // internal rows, so g* is one number) by relative value iteration on the aperiodic
    // transform P̃ = (P + I)/2, r̃ = r/2 (Puterman §8.5.4): min(T̃v − v) ≤ g̃* = g*/2 ≤ max(T̃v − v)
    // holds for every v.
    const std::size_t n = c.states.size();
    for (std::size_t i = 0; i < n; ++i) local[c.states[i]] = static_cast<int>(i);
    std::vector<std::size_t> first(n + 1, 0);
    for (RowIndex k : c.rows) ++first[local[r.row_state(k)] + 1];
    for (std::size_t i = 0; i < n; ++i) first[i + 1] += first[i];
    // c.rows is sorted, hence grouped by state in state order.
    std::vector<double> v(n, 0.0), w(n, 0.0);
    std::vector<RowIndex> greedy(n, kNoRow);
    double rmax = 0.0;
    NonzeroIndex longest = 0;
    for (RowIndex k : c.rows) {
      rmax = std::max(rmax, std::abs(er[k]));
      longest = std::max(longest, r.nz_end(k) - r.nz_begin(k));
    }
    enum { unknown, negative, positive_gain, zero_gain } verdict = unknown;
    double lo = 0.0, hi = 0.0;
    const std::int64_t max_sweeps = std::max<std::int64_t>(
        1000,
        std::min<std::int64_t>(
            1'000'000, 2'000'000'000 / static_cast<std::int64_t>(c.rows.size() * (longest + 1))));
    for (std::int64_t it = 0; it < max_sweeps && verdict == unknown; ++it) {
      lo = std::numeric_limits<double>::infinity();
      hi = -lo;
      double vmax = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        double best = -std::numeric_limits<double>::infinity();
        for (std::size_t q = first[i]; q < first[i + 1]; ++q) {
          const RowIndex k = c.rows[q];
          double acc = 0.0;
          for (NonzeroIndex j = r.nz_begin(k); j < r.nz_end(k); ++j)
            acc += prob[j] * v[local[next[j]]];
          const double val = 0.5 * er[k] + 0.5 * acc + 0.5 * v[i];
          if (val > best) {
            best = val;
            greedy[i] = k;
          }
        }
        w[i] = best;
        lo = std::min(lo, best - v[i]);
        hi = std::max(hi, best - v[i]);
        vmax = std::max(vmax, std::abs(v[i]));
      }
      const double rho = 2.02 * static_cast<double>(longest + 4) * kUnit * (rmax + 2.0 * vmax);
      if (lo > rho)
        verdict = positive_gain;
      else if (hi < -rho)
        verdict = negative;
      else if (hi - lo <= 2.0 * rho)
        verdict = zero_gain;
      const double shift = w[0];
      for (std::size_t i = 0; i < n; ++i) v[i] = w[i] - shift;
    }
    for (StateIndex s : c.states) local[s] = -1;
    if (verdict == negative) continue;

    // Name a row of positive reward on a cycle the greedy policy can repeat forever: a closed
    // class of the greedy policy (a bottom strongly connected component of its graph).
    std::vector<char> state_active(static_cast<std::size_t>(r.num_states()), 0);
    std::vector<char> row_active(static_cast<std::size_t>(r.num_rows()), 0);
    for (StateIndex s : c.states) state_active[s] = 1;
    for (RowIndex k : greedy) row_active[k] = 1;
    std::vector<int> comp;
    const int ncomp = strongly_connected_components(r, state_active, row_active, comp);
    std::vector<char> leaves(static_cast<std::size_t>(ncomp), 0);
    for (RowIndex k : greedy)
      for (NonzeroIndex j = r.nz_begin(k); j < r.nz_end(k); ++j)
        if (prob[j] > 0.0 && comp[next[j]] != comp[r.row_state(k)])
          leaves[comp[r.row_state(k)]] = 1;
    RowIndex culprit = kNoRow;
    for (RowIndex k : greedy)
      if (!leaves[comp[r.row_state(k)]] && (culprit == kNoRow || er[k] > er[culprit])) culprit = k;
    if (culprit == kNoRow) culprit = greedy.front();
    const RowIndex orig = original_row(culprit);
    const Mdp& m = *original_;
    const std::string where = orig == kNoRow
                                  ? "state '" + r.state_name(r.row_state(culprit)) + "'"
                                  : "state '" + m.state_name(m.row_state(orig)) +
                                        "' under action '" + m.row_action_name(orig) + "'";
    const bool cost = m.sense() == Sense::cost;
    const double per_step = m.to_user_value(er[culprit]);
    const std::string what = cost ? "cost" : "reward";
    if (verdict == positive_gain)
      throw SolverError(
          "with discount 1, " + where + " can collect reward forever without terminating (" + what +
          " " + num(per_step) + " per step there, on a cycle it can repeat forever with " +
          (cost ? "average cost at most " + num(-2.0 * lo)
                : "average reward at least " + num(2.0 * lo)) +
          " per step), so the total " + (cost ? "cost is unbounded below" : "reward is unbounded") +
          "; use a discount below 1");
    if (verdict == zero_gain)
      throw SolverError("with discount 1, " + where + " (" + what + " " + num(per_step) +
                        ") lies on a cycle that can be repeated forever with " + what +
                        "s averaging zero but not all zero, so the total " + what +
                        " does not converge; use a discount below 1");
    throw SolverError("with discount 1, could not decide whether the cycles through " + where +
                      " have positive average reward; use a discount below 1");
  }
}

std::vector<double> TotalRewardModel::lift_values(const std::vector<double>& reduced) const {
  if (!reduced_) return reduced;
  std::vector<double> v(static_cast<std::size_t>(original_->num_states()), 0.0);
  for (StateIndex s = 0; s < original_->num_states(); ++s)
    if (!original_->is_terminal(s)) v[s] = reduced[to_reduced_[s]];
  return v;
}

Policy TotalRewardModel::lift_policy(const Policy& reduced) const {
  if (!reduced_) return reduced;
  const Mdp& m = *original_;
  const StateIndex S = m.num_states();
  Policy p(static_cast<std::size_t>(S), kNoRow);
  for (StateIndex s = 0; s < S; ++s)
    if (!m.is_terminal(s) && component_of_[s] < 0) p[s] = row_origin_[reduced[to_reduced_[s]]];
  const auto next = m.next_states();
  const auto prob = m.probabilities();
  for (std::size_t c = 0; c < components_.size(); ++c) {
    const EndComponent& ec = components_[c];
    const RowIndex choice = row_origin_[reduced[to_reduced_[ec.states.front()]]];
    if (choice == kNoRow) {
      // Stay: every state takes its first zero-reward row inside the component.
      for (RowIndex k : ec.rows)
        if (p[m.row_state(k)] == kNoRow) p[m.row_state(k)] = k;
      continue;
    }
    // Exit from z: the others walk to z along zero-reward internal rows (a backward search
    // from z; the component is strongly connected under those rows, so it reaches them all).
    const StateIndex z = m.row_state(choice);
    p[z] = choice;
    auto pos = [&](StateIndex s) {
      return static_cast<std::size_t>(std::lower_bound(ec.states.begin(), ec.states.end(), s) -
                                      ec.states.begin());
    };
    const std::size_t n = ec.states.size();
    std::vector<std::vector<RowIndex>> into(n);
    for (RowIndex k : ec.rows)
      for (NonzeroIndex j = m.nz_begin(k); j < m.nz_end(k); ++j)
        if (prob[j] > 0.0) into[pos(next[j])].push_back(k);
    std::vector<char> done(n, 0);
    std::vector<StateIndex> queue{z};
    done[pos(z)] = 1;
    for (std::size_t q = 0; q < queue.size(); ++q)
      for (RowIndex k : into[pos(queue[q])]) {
        const StateIndex x = m.row_state(k);
        if (done[pos(x)]) continue;
        done[pos(x)] = 1;
        p[x] = k;
        queue.push_back(x);
      }
  }
  return p;
}

// ---- solving ------------------------------------------------------------------------------

namespace {

// The method's own iterations on the prepared model: until the largest change is below ε
// (no certificate is claimed here; policy iteration certifies afterwards).
struct Phase {
  Policy policy;
  std::vector<double> value;
  std::int64_t iterations = 0;
  bool stopped = false;
};

template <class Sweep>
Phase iterate(const Mdp& r, const SolveOptions& o, const char* name, Solution& sol,
              const Stopwatch& clock, Sweep sweep) {
  const auto S = static_cast<std::size_t>(r.num_states());
  Phase ph;
  ph.value.assign(S, 0.0);
  ph.policy.assign(S, kNoRow);
  std::vector<double> work(S, 0.0);
  for (std::int64_t n = 1;; ++n) {
    double lo = 0.0, hi = 0.0;
    const std::int64_t changes = sweep(ph.value, work, ph.policy, lo, hi);
    if (!std::isfinite(lo) || !std::isfinite(hi))
      throw SolverError(std::string(name) + " diverged at iteration " + std::to_string(n));
    IterationRecord rec;
    rec.iteration = n;
    rec.max_change = std::max(std::abs(lo), std::abs(hi));
    rec.span = hi - lo;
    rec.policy_changes = changes;
    rec.bound = std::numeric_limits<double>::infinity();  // certified only after polishing
    rec.seconds = clock.seconds();
    if (o.record_trace) sol.trace.push_back(rec);
    ph.iterations = n;
    if (o.observer && !o.observer(rec)) {
      ph.stopped = true;
      break;
    }
    if (rec.max_change <= o.epsilon) break;
    if (n >= o.max_iterations)
      throw SolverError(std::string(name) + " reached the iteration cap (" + std::to_string(n) +
                            " iterations) with largest change " + num(rec.max_change) +
                            " (discount 1: no bound is certified before convergence); raise "
                            "max_iterations",
                        {OptionField::max_iterations});
  }
  return ph;
}

}  // namespace

Solution solve_total_reward(const Mdp& m, SolveMethod method, const SolveOptions& options) {
  if (!(options.epsilon > 0.0)) throw InvalidArgument("epsilon must be positive");
  Stopwatch clock;
  const TotalRewardModel tm(m);
  const Mdp& r = tm.model();
  const auto S = static_cast<std::size_t>(r.num_states());
  Solution sol;
  sol.method = method;
  Phase ph;
  std::optional<LpResult> lp;
  if (method == SolveMethod::policy_iteration) {
    ph.policy = tm.proper();
  } else if (method == SolveMethod::value_iteration) {
    ph = iterate(
        r, options, "value iteration", sol, clock,
        [&](std::vector<double>& v, std::vector<double>& w, Policy& g, double& lo, double& hi) {
          const auto c = bellman_sweep(r, v, w, g);
          lo = std::numeric_limits<double>::infinity();
          hi = -lo;
          for (std::size_t s = 0; s < S; ++s) {
            lo = std::min(lo, w[s] - v[s]);
            hi = std::max(hi, w[s] - v[s]);
          }
          v.swap(w);
          return c;
        });
  } else if (method == SolveMethod::gauss_seidel) {
    ph = iterate(r, options, "Gauss-Seidel value iteration", sol, clock,
                 [&](std::vector<double>& v, std::vector<double>&, Policy& g, double& lo,
                     double& hi) { return gauss_seidel_sweep(r, v, g, lo, hi); });
  } else if (method == SolveMethod::modified_policy_iteration) {
    std::vector<double> u(S);
    ph = iterate(
        r, options, "modified policy iteration", sol, clock,
        [&](std::vector<double>& v, std::vector<double>& w, Policy& g, double& lo, double& hi) {
          const auto c = bellman_sweep(r, v, w, g);
          lo = std::numeric_limits<double>::infinity();
          hi = -lo;
          for (std::size_t s = 0; s < S; ++s) {
            lo = std::min(lo, w[s] - v[s]);
            hi = std::max(hi, w[s] - v[s]);
          }
          for (int k = 0; k < options.mpi_sweeps; ++k) {
            policy_sweep(r, g, w, u);
            w.swap(u);
          }
          v.swap(w);
          return c;
        });
  } else if (method == SolveMethod::linear_programming) {
    lp = solve_lp(r);
    ph.policy = lp->policy;
    ph.iterations = lp->report.simplex_iterations;
  }

  if (ph.stopped) {  // interrupted before certification: report what we have, unbounded
    sol.value = tm.lift_values(ph.value);
    sol.lower.assign(sol.value.size(), -std::numeric_limits<double>::infinity());
    sol.upper.assign(sol.value.size(), std::numeric_limits<double>::infinity());
    sol.policy = tm.lift_policy(ph.policy);
    sol.error_bound = std::numeric_limits<double>::infinity();
    sol.iterations = ph.iterations;
    sol.partial = true;
    sol.seconds = clock.seconds();
    return sol;
  }

  // Make the candidate proper: a state from which it would never terminate takes the proper
  // policy's row. States that terminated before still do (their paths avoid the changed
  // states), and a changed state moves with positive probability to a lower search layer, so
  // by induction on the layer every state now terminates.
  Policy candidate = ph.policy;
  const auto ok = terminates_under(r, candidate);
  for (std::size_t s = 0; s < S; ++s)
    if (!ok[s]) candidate[s] = tm.proper()[s];

  SolveOptions po = options;
  const std::int64_t offset = method == SolveMethod::policy_iteration ? 0 : ph.iterations;
  if (options.observer)
    po.observer = [&](const IterationRecord& rec) {
      IterationRecord shifted = rec;
      shifted.iteration += offset;
      return options.observer(shifted);
    };
  Solution ps = policy_iteration(r, po, &candidate);

  sol.value = tm.lift_values(ps.value);
  sol.lower = tm.lift_values(ps.lower);
  sol.upper = tm.lift_values(ps.upper);
  sol.policy = tm.lift_policy(ps.policy);
  sol.error_bound = ps.error_bound;
  sol.partial = ps.partial;
  sol.evaluation_method = ps.evaluation_method;
  sol.polish_steps = method == SolveMethod::policy_iteration ? 0 : ps.iterations;
  sol.iterations = offset + ps.iterations;
  for (IterationRecord rec : ps.trace) {
    rec.iteration += offset;
    sol.trace.push_back(rec);
  }
  TotalRewardReport report;
  if (ps.total_reward) report.max_expected_steps = ps.total_reward->max_expected_steps;
  for (const EndComponent& c : tm.components()) report.zero_reward_components.push_back(c.states);
  sol.total_reward = std::move(report);
  if (lp) {
    double dev = 0.0;
    for (std::size_t s = 0; s < S; ++s) dev = std::max(dev, std::abs(lp->value[s] - ps.value[s]));
    lp->report.lp_value_deviation = dev;
    if (tm.reduced()) {
      // The occupancy measure lives on the reduced model's rows; there is no faithful
      // per-row image of it in the original (the collapsed rows are gone).
      lp->report.occupancy.clear();
      lp->report.weights.clear();
    }
    sol.lp = std::move(lp->report);
  }
  sol.seconds = clock.seconds();
  return sol;
}

}  // namespace mdp

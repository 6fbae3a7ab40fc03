#include "mdp/lab/classic/td_lambda.hpp"

#include <cmath>
#include <limits>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/lab/classic/walk19.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kBookRuns = 100;
constexpr int kEpisodes = 10;
constexpr double kReading = 0.02;  // how finely Figures 12.3 and 12.6 can be read
// Figure 12.3's lowest point, and the λ at which the offline λ-return reaches it.
const FigureReading kOfflineLowest{"lowest error of the offline λ-return", 0.25, kReading,
                                   "Figure 12.3"};
constexpr double kLowestLambdaFrom = 0.8, kLowestLambdaTo = 0.95;
// The captions' statements.
constexpr const char* kSlightlyBetter = "slightly better";
constexpr const char* kIdentical = "virtually identical";
constexpr const char* kWorse = "worse";
constexpr const char* kCaption123 = "Figure 12.3 caption";
constexpr const char* kCaption126 = "Figure 12.6 caption";

// The λ range of the lowest point, "0.8" `dash` "0.95".
std::string lowest_lambda_text(const std::string& dash) {
  return format_number(kLowestLambdaFrom) + dash + format_number(kLowestLambdaTo);
}
const std::vector<double> kLambdas{0.0, 0.4, 0.8, 0.9, 0.95, 0.975, 0.99, 1.0};

struct Family {
  std::string algorithm, title, figure;
};

const std::vector<Family> kFamilies{{"offline-lambda-return", "offline λ-return", "Figure 12.3"},
                                    {"td-lambda", "TD(λ)", "Figure 12.6"},
                                    {"true-online-td-lambda", "true online TD(λ)", "Figure 12.8"}};

// The paired difference a − b of two study points, in standard errors (+∞ when a diverged in
// some run and b did not).
double paired_z(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isinf(a[i]) && !std::isinf(b[i])) return std::numeric_limits<double>::infinity();
    if (std::isinf(b[i]) && !std::isinf(a[i])) return -std::numeric_limits<double>::infinity();
    d.push_back(std::isinf(a[i]) ? 0.0 : a[i] - b[i]);
  }
  const Summary m = summarize(d);
  return m.standard_error() > 0 ? m.mean / m.standard_error() : 0.0;
}

}  // namespace

ExperimentInfo td_lambda_info() {
  ExperimentInfo i;
  i.name = "td-lambda";
  i.title = "The λ-return, TD(λ) and true online TD(λ) on the 19-state random walk";
  i.source = "Figures 12.3, 12.6 and 12.8 (Example 7.1's walk)";
  i.description =
      "The 19-state random walk of Figure 7.2. The offline λ-return algorithm (Figure 12.3), "
      "TD(λ) with accumulating traces (Figure 12.6) and true online TD(λ) (Figure 12.8) for "
      "λ = 0 … 1 and α = 0 … 1, with n-step TD beside them: the RMS error over the 19 states at "
      "the end of each of the first 10 episodes, averaged over those episodes and over runs.";
  i.default_runs = kBookRuns;
  i.typical_time = "about 3 s";
  PublishedValue lowest = as_published(kOfflineLowest);
  lowest.value += ", at λ " + lowest_lambda_text("–");
  i.published = {
      zero_alpha_published("error at α = 0 (every λ)"),
      {"offline λ-return vs n-step TD", std::string(kSlightlyBetter) + " at the best α and λ",
       PublishedKind::text, kCaption123},
      {"TD(λ) vs offline λ-return", std::string(kIdentical) + " at low α, " + kWorse + " at high α",
       PublishedKind::text, kCaption126},
      std::move(lowest)};
  i.run = [](const RunOptions& o) { return td_lambda(o); };
  return i;
}

Result td_lambda(const RunOptions& options) {
  const int runs = resolve_runs(options, kBookRuns, "td-lambda");
  const Stopwatch clock;
  Result res =
      start_result(td_lambda_info(), "Sutton & Barto (2nd ed.), Figures 12.3, 12.6 and 12.8", runs,
                   options.seed);
  res.settings = {{"task", "random walk s1–s19, start s10, −1 left, +1 right, γ = 1"},
                  {"methods",
                   "offline λ-return (§12.1, eq. 12.4), TD(λ) accumulating traces (§12.2), true "
                   "online TD(λ) (§12.5); n-step TD (§7.1) for comparison"},
                  {"λ", "0, 0.4, 0.8, 0.9, 0.95, 0.975, 0.99, 1"},
                  {"step sizes", "α = 0.05, 0.10, …, 1.00 (α = 0: no learning, exact)"},
                  {"initial values", "V = 0"},
                  {"measure",
                   "RMS error over the 19 states at the end of each of the first 10 episodes, "
                   "averaged"},
                  {"runs", std::to_string(runs) + " per (method, λ, α) (the book: " +
                               std::to_string(kBookRuns) + ")"}};
  res.notes.push_back(
      "Figure numbers are the 2nd edition's: 12.3 is the offline λ-return algorithm beside "
      "n-step TD, 12.6 TD(λ), 12.8 true online TD(λ); all three are reproduced.");

  const Walk19 walk = walk19();
  const MdpEnvironment env(walk.mdp);
  const double zero = zero_alpha_error(walk);
  res.checks.push_back(zero_alpha_check("error at α = 0 (V = 0, every λ)", zero, "the curves"));

  const std::vector<double> alphas = study_alphas();
  const std::vector<StudyMethod> nstep = n_step_methods(walk);
  const std::size_t points = (kFamilies.size() * kLambdas.size() + nstep.size()) * alphas.size();
  StageProgress progress(options, std::vector<double>(points, 1.0));
  std::size_t stage = 0;
  std::vector<std::vector<StudyCurve>> family_curves;
  for (const Family& f : kFamilies) {
    std::vector<StudyMethod> methods;
    for (double lambda : kLambdas) {
      LearnerConfig c;
      c.algorithm = f.algorithm;
      c.lambda = lambda;
      c.policy = walk.policy;
      methods.push_back({"λ=" + format_number(lambda), c});
    }
    std::vector<StudyCurve> curves = alpha_study(env, methods, alphas, walk.truth, runs, kEpisodes,
                                                 options, progress, stage, &res.threads);
    stage += methods.size() * alphas.size();
    const bool complete = curves.size() == methods.size();
    res.plots.push_back(
        study_plot(f.algorithm, f.figure + ": " + f.title + " on the 19-state walk", curves, zero));
    res.tables.push_back(study_table(f.algorithm, f.title + ": each λ at its best α", curves));
    res.tables.push_back(study_grid(f.algorithm + "-grid", f.title + ": every λ and α", curves));
    family_curves.push_back(std::move(curves));
    if (!complete) {
      res.partial = true;
      break;
    }
  }
  std::vector<StudyCurve> nstep_curves;
  if (!res.partial) {
    nstep_curves = alpha_study(env, nstep, alphas, walk.truth, runs, kEpisodes, options, progress,
                               stage, &res.threads);
    res.partial = nstep_curves.size() < nstep.size();
    res.tables.push_back(study_table("n-step", "n-step TD: each n at its best α", nstep_curves));
  }
  if (res.partial) {
    res.seconds = clock.seconds();
    return res;
  }

  // The lowest point of each family: (curve, α index).
  auto lowest = [](const std::vector<StudyCurve>& curves) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < curves.size(); ++k)
      if (best_alpha(curves[k]).second < best_alpha(curves[best]).second) best = k;
    return std::pair{best, best_alpha(curves[best]).first};
  };
  const auto& offline = family_curves[0];
  const auto& td = family_curves[1];
  const auto& true_online = family_curves[2];
  const auto [ol, oa] = lowest(offline);
  res.checks.push_back(reading_check("offline-lowest",
                                     "offline λ-return: lowest error (" + offline[ol].label +
                                         ", α = " + format_number(offline[ol].alphas[oa], 3) + ")",
                                     kOfflineLowest, offline[ol].error[oa], kBookRuns));
  const double best_lambda = kLambdas[ol];
  res.checks.push_back(
      claim_check("offline-lowest-lambda", "offline λ-return: λ of the lowest error",
                  lowest_lambda_text(" – "), format_number(best_lambda),
                  best_lambda >= kLowestLambdaFrom && best_lambda <= kLowestLambdaTo,
                  kOfflineLowest.source + " (reading)", "intermediate λ"));

  // Figure 12.3: "slightly better [than n-step TD] at the best values of α and λ".
  const auto [nl, na] = lowest(nstep_curves);
  const double z_on = paired_z(nstep_curves[nl].runs[na], offline[ol].runs[oa]);
  res.checks.push_back(claim_check(
      "offline-vs-n-step", "offline λ-return vs n-step TD at their best", kSlightlyBetter,
      format_number(offline[ol].error[oa].mean, 4) + " (" + offline[ol].label + ") vs " +
          format_number(nstep_curves[nl].error[na].mean, 4) + " (" + nstep_curves[nl].label + ")",
      z_on >= -3.0, kCaption123,
      "n-step − λ-return = " + format_number(z_on, 3) +
          " SE (holds unless the λ-return is worse by ≥ 3 SE: 'slightly' need not be "
          "significant)"));

  // Figure 12.6: "virtually identical at low (less than optimal) α values, but TD(λ) was worse
  // at high α values". Low: every α below the offline λ-return's best α for that λ (a λ whose
  // best α is the smallest of the grid has none); virtually identical: the curves differ by no
  // more than the figure can be read (kReading).
  double worst_low = 0.0, worst_excess = -std::numeric_limits<double>::infinity();
  std::string worst_low_at;
  int low_points = 0;
  for (std::size_t l = 0; l < kLambdas.size(); ++l) {
    const std::size_t best = best_alpha(offline[l]).first;
    for (std::size_t i = 0; i < best; ++i) {
      ++low_points;
      std::vector<double> d;
      for (std::size_t r = 0; r < td[l].runs[i].size(); ++r)
        d.push_back(td[l].runs[i][r] - offline[l].runs[i][r]);
      const Summary m = summarize(d);
      // What the difference exceeds the reading precision by, beyond its sampling noise.
      const double excess = std::abs(m.mean) - 3.0 * m.standard_error() - kReading;
      if (excess > worst_excess)
        worst_excess = excess, worst_low = std::abs(m.mean),
        worst_low_at = td[l].label + ", α = " + format_number(alphas[i], 3) + ", SE " +
                       format_number(m.standard_error(), 2);
    }
  }
  res.checks.push_back(claim_check(
      "td-lambda-low-alpha", "TD(λ) vs offline λ-return below the best α (every λ)", kIdentical,
      "closest call: |difference| " + format_number(worst_low, 2) +
          (worst_low_at.empty() ? "" : " (" + worst_low_at + ")"),
      worst_excess <= 0.0, kCaption126,
      "holds if at all " + std::to_string(low_points) +
          " (λ, α) points with α below the λ-return's best α the mean errors differ by at most "
          "the reading precision " +
          format_number(kReading) + " plus 3 SE of the paired difference"));
  // Worse at high α: a sign test per λ ≥ 0.9 at α = 1, since diverging runs (errors of 1e30 and
  // more) make means and standard errors meaningless there.
  int worse = 0, tested = 0;
  double smallest = std::numeric_limits<double>::infinity();
  std::string worse_list;
  for (std::size_t l = 0; l < kLambdas.size(); ++l) {
    if (kLambdas[l] < 0.9) continue;
    ++tested;
    const auto& a = td[l].runs.back();
    const auto& b = offline[l].runs.back();
    int k = 0;
    for (std::size_t i = 0; i < a.size(); ++i) k += a[i] > b[i];
    const double n = static_cast<double>(a.size());
    const double z = (2.0 * k - n) / std::sqrt(n);
    if (z >= 3.0) ++worse;
    smallest = std::min(smallest, z);
    worse_list += (worse_list.empty() ? "" : ", ") + td[l].label + ": " + std::to_string(k) + "/" +
                  std::to_string(a.size());
  }
  res.checks.push_back(significance_claim(
      "td-lambda-high-alpha", "TD(λ) vs offline λ-return at α = 1 (λ ≥ 0.9)", kWorse,
      std::to_string(worse) + " of " + std::to_string(tested) + " λ worse", smallest, kCaption126,
      "sign test per λ, runs where TD(λ) is worse (" + worse_list + "); the smallest margin"));

  // Figure 12.8: true online TD(λ), context.
  const auto [tl, ta] = lowest(true_online);
  const auto [dl, da] = lowest(td);
  res.checks.push_back(info_row(
      "lowest-errors", "lowest error of each method", "",
      "λ-return " + format_number(offline[ol].error[oa].mean, 3) + ", TD(λ) " +
          format_number(td[dl].error[da].mean, 3) + " (" + td[dl].label + "), true online " +
          format_number(true_online[tl].error[ta].mean, 3) + " (" + true_online[tl].label +
          "), n-step " + format_number(nstep_curves[nl].error[na].mean, 3),
      "Figures 12.3, 12.6, 12.8"));
  res.notes.push_back("Run i of every (method, λ, α) draws from Rng(seed, i).");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic

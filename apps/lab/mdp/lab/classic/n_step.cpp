#include "mdp/lab/classic/n_step.hpp"

#include <cmath>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/lab/classic/walk19.hpp"
#include "mdp/util/stopwatch.hpp"

namespace mdp::classic {

namespace {

constexpr int kBookRuns = 100;
constexpr int kEpisodes = 10;
// Figure 7.2's lowest point, and the n whose curves reach it.
const FigureReading kLowest{"lowest error of the figure", 0.26, 0.02, "Figure 7.2"};
constexpr int kLowestN[] = {4, 8};
constexpr const char* kIntermediateBest = "intermediate n perform best";
constexpr const char* kIntermediateSource = "§7.1";

// "4 or 8".
std::string lowest_n_text() {
  return std::to_string(kLowestN[0]) + " or " + std::to_string(kLowestN[1]);
}

}  // namespace

ExperimentInfo n_step_info() {
  ExperimentInfo i;
  i.name = "n-step";
  i.title = "n-step TD on the 19-state random walk";
  i.source = "Example 7.1, Figure 7.2";
  i.description =
      "The 19-state random walk (−1 on the left, +1 on the right, γ = 1, V = 0 initially). "
      "n-step TD for n = 1, 2, 4, …, 512 and α from 0 to 1: the RMS error over the 19 states at "
      "the end of each of the first 10 episodes, averaged over those episodes and over runs.";
  i.default_runs = kBookRuns;
  i.typical_time = "about 2 s";
  PublishedValue lowest = as_published(kLowest);
  lowest.value += ", at n = " + lowest_n_text();
  i.published = {zero_alpha_published("error at α = 0 (every n)"),
                 {"which n", kIntermediateBest, PublishedKind::text, kIntermediateSource},
                 std::move(lowest)};
  i.run = [](const RunOptions& o) { return n_step(o); };
  return i;
}

Result n_step(const RunOptions& options) {
  const int runs = resolve_runs(options, kBookRuns, "n-step");
  const Stopwatch clock;
  Result res = start_result(n_step_info(), "Sutton & Barto (2nd ed.), Example 7.1, Figure 7.2",
                            runs, options.seed);
  res.settings = {
      {"task", "random walk s1–s19, start s10, −1 left, +1 right, γ = 1"},
      {"method", "n-step TD (§7.1), n = 1, 2, 4, …, 512"},
      {"step sizes", "α = 0.05, 0.10, …, 1.00 (α = 0: no learning, exact)"},
      {"initial values", "V = 0"},
      {"measure", "RMS error over the 19 states at the end of each of the first " +
                      std::to_string(kEpisodes) + " episodes, averaged"},
      {"runs", std::to_string(runs) + " per (n, α) (the book: " + std::to_string(kBookRuns) + ")"}};

  const Walk19 walk = walk19();
  const MdpEnvironment env(walk.mdp);
  const double zero = zero_alpha_error(walk);
  res.checks.push_back(exact_check("true-values", "true values: policy evaluation vs (k − 10)/10",
                                   0.0, walk.truth_deviation, 1e-12, "Example 7.1"));
  res.checks.push_back(
      zero_alpha_check("error at α = 0 (V = 0, every n)", zero, "Figure 7.2's curves"));

  const std::vector<StudyMethod> methods = n_step_methods(walk);
  const std::vector<double> alphas = study_alphas();
  StageProgress progress(options, std::vector<double>(methods.size() * alphas.size(), 1.0));
  const std::vector<StudyCurve> curves = alpha_study(env, methods, alphas, walk.truth, runs,
                                                     kEpisodes, options, progress, 0, &res.threads);
  res.partial = curves.size() < methods.size();
  res.plots.push_back(study_plot("error-vs-alpha",
                                 "Figure 7.2: performance of n-step TD on the 19-state random walk",
                                 curves, zero));
  res.tables.push_back(study_table("best", "Each n at its best α", curves));
  res.tables.push_back(study_grid("grid", "Average RMS error for every n and α", curves));

  if (!res.partial) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < curves.size(); ++k)
      if (best_alpha(curves[k]).second < best_alpha(curves[best]).second) best = k;
    const auto [ia, lowest] = best_alpha(curves[best]);
    const int best_n = methods[best].config.n;
    res.checks.push_back(reading_check("lowest-error",
                                       "lowest error (" + curves[best].label + ", α = " +
                                           format_number(curves[best].alphas[ia], 3) + ")",
                                       kLowest, curves[best].error[ia], kBookRuns));
    res.checks.push_back(
        claim_check("lowest-n", "n of the lowest error", lowest_n_text(), std::to_string(best_n),
                    best_n == kLowestN[0] || best_n == kLowestN[1], kLowest.source + " (reading)",
                    "the n whose best α is lowest"));
    // "Intermediate n performed best": the best n is neither extreme, and both extremes (n = 1,
    // TD(0), and n = 512, Monte Carlo for these 10 episodes) are worse at their own best α.
    auto margin = [&](std::size_t k) {
      const auto [i, e] = best_alpha(curves[k]);
      std::vector<double> d;
      for (int r = 0; r < runs; ++r)
        d.push_back(curves[k].runs[i][static_cast<std::size_t>(r)] -
                    curves[best].runs[ia][static_cast<std::size_t>(r)]);
      const Summary m = summarize(d);
      return m.standard_error() > 0 ? m.mean / m.standard_error() : 0.0;
    };
    const double z1 = margin(0), zmax = margin(curves.size() - 1);
    res.checks.push_back(significance_claim(
        "intermediate-n", "intermediate n best", kIntermediateBest,
        "best n = " + std::to_string(best_n) + "; n = 1 worse by " + format_number(z1, 3) +
            " SE, n = 512 by " + format_number(zmax, 3) + " SE",
        std::min(z1, zmax), kIntermediateSource,
        "1 < best n < 512, and the smaller margin by which n = 1 and n = 512 (each at its best "
        "α) are worse, paired runs",
        best_n > 1 && best_n < 512));
  }
  res.notes.push_back(
      "The lowest point is a minimum over 200 noisy means, which biases it slightly low.");
  res.notes.push_back("Run i of every (n, α) draws from Rng(seed, i).");
  res.seconds = clock.seconds();
  return res;
}

}  // namespace mdp::classic

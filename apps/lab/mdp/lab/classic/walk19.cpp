#include "mdp/lab/classic/walk19.hpp"

#include <cmath>

#include "mdp/env/mdp_environment.hpp"
#include "mdp/experiment/reference.hpp"
#include "mdp/problems/random_walk.hpp"

namespace mdp::classic {

namespace {

// The error at α = 0 that Figures 7.2 and 12.3 start from: V = 0 against the truth.
constexpr const char* kZeroAlphaFormula = "√0.3";
const double kZeroAlphaError = std::sqrt(0.3);
constexpr const char* kTruthRange = "−0.9 … 0.9";

}  // namespace

Walk19 walk19() {
  problems::Problem p = problems::random_walk({19, -1.0, 1.0, 1.0});
  Walk19 w{std::move(p.mdp), {}, {}, 0.0};
  w.truth.assign(static_cast<std::size_t>(w.mdp.num_states()), 0.0);
  for (StateIndex s = 1; s <= 19; ++s) w.truth[s] = (s - 10) / 10.0;  // Example 7.1
  w.policy = uniform_policy(w.mdp);
  const MdpSampler sampler(w.mdp);
  const ExactReference ref = prediction_reference(w.mdp, w.policy, sampler.start_distribution());
  for (StateIndex s = 1; s <= 19; ++s)
    w.truth_deviation = std::max(w.truth_deviation, std::abs(ref.v[s] - w.truth[s]));
  return w;
}

std::vector<double> study_alphas() {
  std::vector<double> a;
  for (int i = 1; i <= 20; ++i) a.push_back(i / 20.0);
  return a;
}

double zero_alpha_error(const Walk19& walk) {
  std::vector<char> counted(walk.truth.size(), 0);
  for (StateIndex s = 0; s < walk.mdp.num_states(); ++s) counted[s] = !walk.mdp.is_terminal(s);
  const std::vector<double> zero(walk.truth.size(), 0.0);
  return rms_error(zero, walk.truth, counted);
}

PublishedValue zero_alpha_published(std::string quantity) {
  return {std::move(quantity),
          std::string(kZeroAlphaFormula) + " = " + format_number(kZeroAlphaError),
          PublishedKind::exact, std::string("V = 0 vs ") + kTruthRange};
}

Check zero_alpha_check(std::string quantity, double measured, const std::string& curves) {
  return exact_check("alpha-0", std::move(quantity), kZeroAlphaError, measured, 1e-12,
                     curves + " start at " + format_number(kZeroAlphaError, 2));
}

std::vector<StudyMethod> n_step_methods(const Walk19& walk) {
  std::vector<StudyMethod> methods;
  for (int n = 1; n <= 512; n *= 2) {
    LearnerConfig c;
    c.algorithm = "td-n";
    c.n = n;
    c.policy = walk.policy;
    methods.push_back({"n=" + std::to_string(n), c});
  }
  return methods;
}

Plot study_plot(std::string id, std::string title, const std::vector<StudyCurve>& curves,
                double zero_error) {
  Plot p;
  p.id = std::move(id);
  p.title = std::move(title);
  p.x_label = "α";
  p.y_label = "average RMS error over 19 states and first 10 episodes";
  p.y_min = 0.25;
  p.y_max = 0.55;
  for (const auto& sc : curves) {
    Curve c;
    c.name = sc.label;
    c.x.push_back(0.0);
    c.y.push_back(zero_error);
    for (std::size_t i = 0; i < sc.alphas.size(); ++i) {
      c.x.push_back(sc.alphas[i]);
      c.y.push_back(sc.error[i].mean);
    }
    p.curves.push_back(std::move(c));
  }
  return p;
}

Table study_table(std::string id, std::string title, const std::vector<StudyCurve>& curves) {
  Table t;
  t.id = std::move(id);
  t.title = std::move(title);
  t.columns = {"method", "best α", "error at best α", "error at α = 0.1", "error at α = 1"};
  for (const auto& c : curves) {
    const auto [i, best] = best_alpha(c);
    auto at = [&](double alpha) {
      for (std::size_t j = 0; j < c.alphas.size(); ++j)
        if (std::abs(c.alphas[j] - alpha) < 1e-12)
          return Cell{format_number(c.error[j].mean, 3), c.error[j].mean};
      return text_cell("-");
    };
    t.rows.push_back(
        {text_cell(c.label), number_cell(c.alphas[i], 3),
         Cell{format_number(best, 4) + " ± " + format_number(c.error[i].standard_error(), 2), best},
         at(0.1), at(1.0)});
  }
  return t;
}

Table study_grid(std::string id, std::string title, const std::vector<StudyCurve>& curves) {
  Table t;
  t.id = std::move(id);
  t.title = std::move(title);
  t.columns = {"method"};
  if (!curves.empty())
    for (double a : curves.front().alphas) t.columns.push_back("α=" + format_number(a, 3));
  for (const auto& c : curves) {
    std::vector<Cell> row{text_cell(c.label)};
    for (const auto& e : c.error) row.push_back(number_cell(e.mean, 3));
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace mdp::classic

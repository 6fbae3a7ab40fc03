#pragma once
/// @file
/// The 19-state random walk of Example 7.1, shared by the parameter studies of Figure 7.2
/// (n-step TD) and Figures 12.3, 12.6 and 12.8 (λ-methods).

#include <string>
#include <vector>

#include "mdp/lab/classic/prediction_curves.hpp"
#include "mdp/lab/classic/registry.hpp"
#include "mdp/model/mdp.hpp"
#include "mdp/model/policy.hpp"

namespace mdp::classic {

/// The 19-state walk and what the studies measure against.
struct Walk19 {
  Mdp mdp;  ///< s1 … s19 between `left` (−1) and `right` (+1), start s10, γ 1
  std::vector<double> truth;  ///< the true values −0.9, −0.8, …, 0.9 (closed form; 0 at the ends)
  StochasticPolicy policy;  ///< the one action, "walk"
  /// max |V^π − truth| with V^π from the solver suite's policy evaluation (a cross-check).
  double truth_deviation = 0.0;
};

/// Builds the walk (problems/random_walk.hpp, `states=19`) and its true values.
Walk19 walk19();

/// The α grid of the studies: 0.05, 0.10, …, 1.00 (α = 0 is known exactly: nothing moves).
std::vector<double> study_alphas();

/// The error at α = 0: RMS of V = 0 against the truth, √(Σ (k/10)² / 19) = √0.3.
double zero_alpha_error(const Walk19& walk);

/// The published-list entry of the error at α = 0 (the book's √0.3 = 0.5477, from V = 0
/// against −0.9 … 0.9) under the name `quantity`.
PublishedValue zero_alpha_published(std::string quantity);

/// The exact check ("alpha-0") of the `measured` error at α = 0 against the book's √0.3
/// (|Δ| ≤ 1e-12), sourced "`curves` start at 0.55" (the value as the figures draw it).
Check zero_alpha_check(std::string quantity, double measured, const std::string& curves);

/// n-step TD for n = 1, 2, 4, …, 512 (Figure 7.2).
std::vector<StudyMethod> n_step_methods(const Walk19& walk);

/// The curves of a study as a plot (error against α, one curve per method), clipped at the
/// book's 0.55; α = 0 is drawn from `zero_error`.
Plot study_plot(std::string id, std::string title, const std::vector<StudyCurve>& curves,
                double zero_error);

/// A table of each method's best α and error (± standard error).
Table study_table(std::string id, std::string title, const std::vector<StudyCurve>& curves);

/// The full grid (method × α) of mean errors, for JSON and CSV readers.
Table study_grid(std::string id, std::string title, const std::vector<StudyCurve>& curves);

}  // namespace mdp::classic

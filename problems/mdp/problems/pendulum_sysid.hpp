#pragma once
/// @file
/// System identification of the pendulum (notes §5, "System identification"): record a few
/// seconds of noisy trajectories from the true plant, fit (m, M, l) by least squares on the
/// one-step predictions with NLopt, and report how far the fit is from the truth.
///
/// **What the data can identify.** Dividing the equation of motion by l gives
///   θ̈ = (g/l · sin θ − μ ω² sin θ cos θ − (a/l) cos θ · u) / (4/3 − μ cos² θ),
/// with μ = m/(m+M) and a = 1/(m+M): the dynamics depend on (m, M, l) only through g/l,
/// μ and a/l, which map one-to-one back to (l, m+M, m) when g is known. So all three are
/// identifiable in principle, but not equally well: l is pinned by the oscillation frequency
/// (g/l), m+M by the force gain (a/l), while μ enters only through the small ω² sin θ cos θ
/// and cos² θ terms — so m (= μ(m+M)) is always the worst-determined parameter.

#include <cstdint>
#include <string>
#include <vector>

#include "mdp/problems/pendulum.hpp"
#include "mdp/sysid/least_squares.hpp"

namespace mdp::problems {

/// One recorded trajectory: measured states and the commanded forces between them.
struct PendulumRecording {
  std::vector<PendulumState> measured;  ///< T+1 measurements, with sensor noise
  std::vector<double> commanded;        ///< T commanded forces (the actuator noise is unseen)
};

/// How the data are recorded.
struct PendulumRecordingOptions {
  int trajectories = 2;       ///< independent trajectories
  double seconds = 5.0;       ///< length of each (s)
  double sigma_theta = 0.01;  ///< sensor noise on θ (rad, Gaussian)
  double sigma_omega = 0.05;  ///< sensor noise on ω (rad/s, Gaussian)
  /// The forces drawn uniformly every control period (N).
  std::vector<double> forces{-50.0, -10.0, 0.0, 10.0, 50.0};
  std::uint64_t seed = 1;                       ///< trajectory i uses Rng(seed, stream_offset+i)
  std::uint64_t stream_offset = 2'000'000'000;  ///< keeps these draws apart from others
};

/// Records noisy trajectories of `truth` (with its actuator noise): each starts at
/// θ ~ U(−π, π), ω ~ U(−1, 1) and applies a random force every period (the pole swings freely:
/// no failure, the whole circle is visited).
std::vector<PendulumRecording> record_pendulum_data(const PendulumSimulator& truth,
                                                    const PendulumRecordingOptions& options);

/// Options of the fit.
struct PendulumFitOptions {
  PendulumPlant initial{9.8, 1.0, 4.0, 1.0};    ///< the start of the search (g is taken as known)
  PendulumPlant lower{9.8, 0.05, 0.05, 0.05};   ///< lower bounds on m, M, l
  PendulumPlant upper{9.8, 50.0, 200.0, 10.0};  ///< upper bounds on m, M, l
  /// Residual weight of θ: its prediction errors are divided by this (the sensor noise, rad).
  double sigma_theta = 0.01;
  /// Residual weight of ω: its prediction errors are divided by this (rad/s).
  double sigma_omega = 0.05;
  LeastSquaresOptions solver;  ///< the NLopt algorithm and tolerances
};

/// The fitted plant.
struct PendulumFit {
  PendulumPlant plant;  ///< m, M, l fitted (g as given)
  LeastSquaresFit fit;  ///< the optimiser's report (evaluations, standard errors of m, M, l)
  std::int64_t transitions = 0;  ///< one-step predictions in the fit
  double seconds_of_data = 0.0;  ///< total recorded time
};

/// Fits m, M, l by minimising Σ_t [(Δθ_t/σ_θ)² + (Δω_t/σ_ω)²], where Δ is the measured state
/// at t+1 minus the prediction of `structure` (its period, sub-steps and g; mass and length
/// replaced by the candidate's) from the measured state at t under the commanded force.
PendulumFit fit_pendulum_plant(const std::vector<PendulumRecording>& data,
                               const PendulumSimulator& structure,
                               const PendulumFitOptions& options = {});

/// |estimate − truth| / |truth|.
inline double relative_error(double estimate, double truth) noexcept {
  return std::abs(estimate - truth) / std::abs(truth);
}

}  // namespace mdp::problems

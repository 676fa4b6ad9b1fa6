#pragma once
/// @file simplified_fit.hpp
/// Fitting the estimators' simplified MF (SimplifiedMf) to the full MF over the loads and
/// slips a manoeuvre visits (docs/identification.md, "Simplified MF").
///
/// With the estimator's friction potential fixed at its definition, mu_max = lambda mu_ref
/// (mu_ref = the plant's mu_max at lambda = 1, peak friction at the static loads), the shape
/// coefficients theta (default E_drive, E_brake, k1, k2, k3; optionally C) minimise
///   sum_i ( F_x,simplified(F_z,i, kappa_i, lambda_i mu_ref; theta)
///           - F_x0(F_z,i, kappa_i; LMUX = lambda_i) )^2 / F_z,i^2
/// (friction-coefficient units, so light and heavy loads count alike) by Levenberg-Marquardt on
/// the exact AD Jacobian, within 1 < C < 2, E <= 1 and the bounds of SimplifiedFitOptions.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "motomu/identification/least_squares.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu {
struct TruthSample;  // log/log.hpp: only visitedPoints reads them
}  // namespace motomu

namespace motomu::identification {

/// A load and slip of one wheel as visited, with the road factor in effect.
struct VisitedPoint {
  double fz = 0.0;          ///< N
  double kappa = 0.0;       ///< -
  double lambda_mux = 1.0;  ///< road scaling (LMUX of the plant tyre)
};

/// The points of one tyre: the full MF they are compared with and the mu_max reference.
struct SimplifiedFitSet {
  std::string name;           ///< e.g. "front" (for reports)
  MfTyre tyre;                ///< full MF; its LMUX is replaced by each point's lambda_mux
  double mu_reference = 1.0;  ///< estimator's mu_max at lambda = 1
  std::vector<VisitedPoint> points;
};

/// The fitted shape coefficients of SimplifiedMf.
enum class SimplifiedParameter { kC, kEDrive, kEBrake, kKx1, kKx2, kKx3 };
const char* toString(SimplifiedParameter p);  ///< "c", "e_drive", "e_brake", "kx1", "kx2", "kx3"
/// The parameter named `name` (as toString writes it), or nullopt for another name.
std::optional<SimplifiedParameter> simplifiedParameterFromString(std::string_view name);

struct SimplifiedFitOptions {
  /// Fitted coefficients (kx2, kx3 are ignored for the proportional law and kx3 for the linear
  /// law). Default: E and the K_x law; C stays PCX1 LCX. The manoeuvres stay below the peak,
  /// where C is not identifiable: fitted with the others it runs to its lower bound (measured
  /// C = 1.013 on paper_sawtooth), which moves the simplified MF's peak to very large slip.
  std::vector<SimplifiedParameter> parameters = {
      SimplifiedParameter::kEDrive, SimplifiedParameter::kEBrake, SimplifiedParameter::kKx1,
      SimplifiedParameter::kKx2, SimplifiedParameter::kKx3};
  double c_lower = 1.01, c_upper = 1.99;  ///< 1 < C < 2 (SimplifiedMf::fromTyre)
  double e_lower = -10.0, e_upper = 1.0;  ///< E <= 1
  double kx1_lower = 1.0, kx1_upper = 200.0;
  double kx2_lower = -100.0, kx2_upper = 100.0;
  double kx3_lower = -5.0, kx3_upper = 5.0;
  int max_iterations = 200;
  /// @throws std::invalid_argument for an empty or repeated parameter list or empty bounds.
  void validate() const;
};

struct SimplifiedFitResult {
  SimplifiedMf fitted;
  int points = 0;
  /// Friction-coefficient error |F_x,simplified - F_x0| / F_z over all points, before (the
  /// start, e.g. SimplifiedMf::fromTyre) and after the fit.
  double rms_before = 0.0, rms_after = 0.0;
  double max_before = 0.0, max_after = 0.0;
  int iterations = 0;
  std::string status;
  /// Requested coefficients kept at the start value because the points cannot identify them:
  /// E_drive (E_brake) with fewer than 10 driving (braking) points at |F_x0| >= 25 % of the
  /// peak, e.g. the front tyre's E_drive on a bike with rear-wheel drive.
  std::vector<SimplifiedParameter> kept;
};

/// One point of the simplified fit: the full MF's force at a visited load and slip.
struct SimplifiedTarget {
  double fz = 0.0, kappa = 0.0;
  double mu_max = 1.0;   ///< lambda mu_ref
  double fx_full = 0.0;  ///< F_x0 of the full MF at LMUX = lambda
};

/// The full-MF targets of the sets. @throws InputError for a point with F_z <= 0 or not finite.
std::vector<SimplifiedTarget> simplifiedTargets(const std::vector<SimplifiedFitSet>& sets);

/// r_i = (F_x,simplified(theta) - F_x0,i) / F_z,i of the coefficients `parameters` and the
/// exact Jacobian (AD through simplifiedMfForce); the other coefficients from `start`.
class SimplifiedResiduals final : public LeastSquaresProblem {
 public:
  SimplifiedResiduals(const SimplifiedMf& start, std::vector<SimplifiedTarget> targets,
                      std::vector<SimplifiedParameter> parameters);
  int parameterCount() const override { return static_cast<int>(ids_.size()); }
  int residualCount() const override { return static_cast<int>(targets_.size()); }
  void evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd& residuals,
                Eigen::MatrixXd* jacobian) const override;
  /// `start` with theta written in.
  SimplifiedMf at(const Eigen::VectorXd& theta) const;

 private:
  SimplifiedMf start_;
  std::vector<SimplifiedTarget> targets_;
  std::vector<SimplifiedParameter> ids_;
};

/// Fits `start`'s coefficients to the sets (all sets share one simplified MF, e.g. front and
/// rear points for an estimator with one tyre model on both wheels).
/// @throws InputError if there are no points or a point has F_z <= 0 or is not finite;
/// std::invalid_argument for invalid options.
SimplifiedFitResult fitSimplifiedMf(const SimplifiedMf& start,
                                    const std::vector<SimplifiedFitSet>& sets,
                                    const SimplifiedFitOptions& options = {});

/// The (F_z, kappa, lambda_mux) of wheel 1 (front) or 2 (rear) at every `stride`-th sample of
/// a log's truth columns (a simulation's `log.truth`) with v_x >= min_speed.
/// @throws std::invalid_argument for a wheel other than 1, 2 or stride < 1.
std::vector<VisitedPoint> visitedPoints(const std::vector<TruthSample>& truth, int wheel,
                                        int stride = 10, double min_speed = 2.0);

}  // namespace motomu::identification

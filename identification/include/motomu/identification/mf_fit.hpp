#pragma once
/// @file mf_fit.hpp
/// Identification of Magic Formula longitudinal parameters from measured mu-kappa points
/// (docs/identification.md).
///
///   minimise_theta  sum_i rho( sqrt(w_i) (y_i(theta) - y_i^meas) ),  lower <= theta <= upper,
///   y_i = F_x0(F_z,i, kappa_i, gamma_i, V_x,i, p_i; theta)  (or F_x0 / F_z,i for mu data),
///
/// theta any subset of mfParameters(), the rest from the base `.tir`. Exact Jacobian by AD
/// through pureLongitudinalForceWith (no finite differences). 95 % intervals from the
/// Gauss-Newton covariance at the optimum:
///   Cov = s^2 (J^T J)^{-1},  s^2 = sum r_i^2 / (n - p)   (squared loss),
///   Cov = [sum psi(r_i)^2 / (n - p)] / [(sum psi'(r_i) / n)^2] (J^T J)^{-1}   (Huber),
///   CI = theta_j -/+ t_{0.975, n-p} sqrt(Cov_jj).

#include <Eigen/Core>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "motomu/identification/fit_data.hpp"
#include "motomu/identification/least_squares.hpp"
#include "motomu/identification/mf_parameters.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu::identification {

struct MfFitOptions {
  /// `.tir` names of the parameters to fit (case-insensitive), each once.
  std::vector<std::string> parameters;
  /// Bounds replacing the defaults of mfParameters(), by name: {lower, upper}, lower < upper,
  /// finite. Only for fitted parameters.
  std::map<std::string, std::pair<double, double>> bounds;
  LossFunction loss = LossFunction::kSquared;
  /// Huber threshold in the data's unit (N or -); 0 = automatic: 1.345 times the robust scale
  /// 1.4826 median|r_i| of a squared-loss fit.
  double huber_delta = 0.0;
  LocalAlgorithm local = LocalAlgorithm::kLevenbergMarquardt;
  /// kNone: multi-start local fits; else a global stage over the bounds, polished locally, and
  /// a local fit from the start values: the lower cost of the two is the result.
  GlobalAlgorithm global = GlobalAlgorithm::kNone;
  /// Local starts without a global stage: the base values (clamped into the bounds) and
  /// starts - 1 points drawn uniformly in the bounds (seeded); the lowest cost wins. >= 1.
  int starts = 4;
  unsigned seed = 1;
  int max_iterations = 200;           ///< per local run
  int global_evaluations = 0;         ///< 0 = 500 per parameter
  double correlation_warning = 0.95;  ///< warn for |rho_jk| above this, in (0, 1]
  /// Non-identifiable if the smallest eigenvalue of the column-scaled J^T J (unit diagonal)
  /// is below this times the largest (the data cannot separate some parameter combination).
  double min_eigenvalue_ratio = 1e-10;

  /// @throws InputError (file "fit options", the key: "parameters", "bounds NAME", ...) for an
  /// unknown or duplicate parameter, no parameters, contradictory or non-finite bounds, a bound
  /// for a parameter that is not fitted, starts < 1, huber_delta < 0, max_iterations < 1.
  void validate() const;
};

struct FittedParameter {
  std::string name;
  MfParameter id = MfParameter::kLmux;
  double start = 0.0;  ///< base value (clamped into the bounds)
  double value = 0.0;
  double lower = 0.0, upper = 0.0;  ///< bounds used
  double std_error = 0.0;           ///< sqrt(Cov_jj)
  /// value -+ t_0.975 std_error, cut to [lower, upper] (never crossing a bound)
  double ci95_lower = 0.0, ci95_upper = 0.0;
  bool at_bound = false;  ///< the optimum lies on a bound (the interval is then only indicative)
};

struct MfFitResult {
  MfTyre tyre;  ///< base tyre with the fitted values
  std::vector<FittedParameter> parameters;
  Eigen::MatrixXd covariance;   ///< p x p
  Eigen::MatrixXd correlation;  ///< p x p, unit diagonal
  FitTarget target = FitTarget::kForce;
  int points = 0;
  double rmse = 0.0;            ///< sqrt(mean (y_i - y_i^meas)^2), unweighted, data unit
  double residual_scale = 0.0;  ///< s (squared) or the robust scale (Huber), weighted
  double cost = 0.0;            ///< sum rho at the optimum
  LossFunction loss = LossFunction::kSquared;
  double huber_delta = 0.0;           ///< threshold used (0 for squared)
  int iterations = 0;                 ///< over all local runs and the global stage
  int evaluations = 0;                ///< residual evaluations over all stages
  int starts = 0;                     ///< local runs
  std::string algorithm;              ///< e.g. "LM, 4 starts" or "GN_CRS2_LM + LM"
  std::string status;                 ///< status of the run that gave the optimum
  double t_quantile = 0.0;            ///< t_{0.975, n - p} used for the intervals
  double min_eigenvalue_ratio = 0.0;  ///< of the column-scaled J^T J at the optimum
  std::vector<std::string> warnings;  ///< correlations > threshold, parameters at bounds, E > 1
};

/// The residuals r_i = sqrt(w_i) (y_i(theta) - y_i^meas) of `parameters` (theta) and their
/// exact Jacobian (AD through pureLongitudinalForceWith); the other coefficients from `base`.
class MfResiduals final : public LeastSquaresProblem {
 public:
  /// `data` must outlive the object.
  MfResiduals(const MfTyre& base, const FitData& data, std::vector<MfParameter> parameters);
  int parameterCount() const override { return static_cast<int>(ids_.size()); }
  int residualCount() const override { return static_cast<int>(data_.points.size()); }
  void evaluate(const Eigen::VectorXd& theta, Eigen::VectorXd& residuals,
                Eigen::MatrixXd* jacobian) const override;
  /// `base` with theta written in.
  MfTyre tyreAt(const Eigen::VectorXd& theta) const;

 private:
  MfTyre base_;
  const FitData& data_;
  std::vector<MfParameter> ids_;
  std::vector<double> dpi_, sqrt_w_, scale_;
};

/// Fits options.parameters of `base` to `data`.
/// @throws InputError for invalid options (MfFitOptions::validate), fewer points than
/// parameters + 1, and a non-identifiable parameter: the error's key names the parameter, the
/// message why (one load for a load-dependent coefficient, no small-slip points for a
/// stiffness or shift parameter, no points near the peak for a peak, shape or curvature
/// parameter, one slip sign for PEX4, one camber or pressure for PDX3 / PPX*, pressure terms on
/// an MF 5.2 tyre, or a parameter combination the data cannot separate: rank of J^T J).
MfFitResult fitMagicFormula(const MfTyre& base, const FitData& data, const MfFitOptions& options);

/// Model values y_i (F_x0 or mu, per data.target) of a tyre at the data points.
Eigen::VectorXd modelValues(const MfTyre& tyre, const FitData& data);

/// Two-sided Student-t quantile t_{q, dof} (q in (0.5, 1), dof >= 1), accurate to < 1e-6 for
/// q = 0.975.
double studentTQuantile(double q, int dof);

}  // namespace motomu::identification

#pragma once
/// @file information.hpp
/// The information limit of a friction step: the posterior Cramer-Rao bound (PCRB) on mu_max
/// after a step at t_s, from the simulated truth and the scenario's sensor noise, and the
/// information delay (the earliest t - t_s with 2 sigma_CRLB(t) <= band mu_max). Formulation,
/// presumptions and measurements: docs/information.md.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <stdexcept>
#include <vector>

#include "motomu/core/covariance.hpp"
#include "motomu/estimation/friction_model.hpp"
#include "motomu/log/log.hpp"
#include "motomu/simulation/sensors.hpp"

namespace motomu {
struct Scenario;
}

namespace motomu::harness {

/// Covariance form of the PCRB recursion of z_{k+1} = f(z_k) (no process noise),
/// y_k = h(z_k) + v_k, v_k ~ N(0, diag(sigma^2)), Jacobians F_k, H_k at the true z_k:
///   update:  S = H P H^T + R,  K = P H^T S^-1,  P <- (I - K H) P (I - K H)^T + K R K^T
///   predict: P <- F P F^T
/// which is J_k = (F J_{k-1}^-1 F^T)^-1 + H^T R^-1 H in information form (Tichavsky et al.
/// 1998; for additive Gaussian noise the PCRB is the Riccati recursion at the truth).
template <int N, int M>
class CrbRecursion {
 public:
  using Matrix = Eigen::Matrix<double, N, N>;
  using Vector = Eigen::Matrix<double, N, 1>;
  using MeasurementJacobian = Eigen::Matrix<double, M, N>;
  using MeasurementVector = Eigen::Matrix<double, M, 1>;

  /// Prior P_0 = diag(prior_sigma^2). @throws std::invalid_argument if an entry is not > 0.
  explicit CrbRecursion(const Vector& prior_sigma) {
    if (!(prior_sigma.array() > 0.0).all() || !prior_sigma.allFinite()) {
      throw std::invalid_argument("CrbRecursion: prior sigmas must be finite and > 0");
    }
    p_ = prior_sigma.array().square().matrix().asDiagonal();
  }
  /// Prior P_0 = `prior_covariance` (symmetrised). @throws std::invalid_argument if it is not
  /// finite or not positive definite.
  static CrbRecursion fromCovariance(const Matrix& prior_covariance) {
    const Matrix p = 0.5 * (prior_covariance + prior_covariance.transpose());
    if (!p.allFinite() || Eigen::LLT<Matrix>(p).info() != Eigen::Success) {
      throw std::invalid_argument("CrbRecursion: prior covariance not positive definite");
    }
    CrbRecursion crb(Vector::Ones());
    crb.p_ = p;
    return crb;
  }
  /// One measurement with Jacobian h and noise sigmas (each > 0); returns false (and leaves
  /// P unchanged) if h or S is not usable (non-finite, S not positive definite).
  bool update(const MeasurementJacobian& h, const MeasurementVector& noise_sigma) {
    if (!h.allFinite()) return false;
    const Eigen::Matrix<double, M, M> r = noise_sigma.array().square().matrix().asDiagonal();
    const Eigen::Matrix<double, M, M> s = h * p_ * h.transpose() + r;
    const Eigen::LLT<Eigen::Matrix<double, M, M>> llt(s);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::Matrix<double, N, M> k = llt.solve(h * p_).transpose();  // P H^T S^-1
    josephUpdate(p_, k, h, r);
    return true;
  }
  /// P <- F P F^T; returns false (P unchanged) if F is not finite.
  bool predict(const Matrix& f) {
    if (!f.allFinite()) return false;
    p_ = f * p_ * f.transpose();
    symmetrize(p_);
    return true;
  }
  /// P_ii <- P_ii + variance: process noise on entry i (a random walk). Ignored unless
  /// variance is finite and >= 0.
  void addProcessNoise(int i, double variance) {
    if (std::isfinite(variance) && variance >= 0.0) p_(i, i) += variance;
  }
  const Matrix& covariance() const { return p_; }
  /// sqrt(P_ii): the bound on the standard deviation of entry i.
  double sigma(int i) const { return std::sqrt(std::max(p_(i, i), 0.0)); }

 private:
  Matrix p_;
};

/// Extended state of the bound: z = [v_x, omega_1, omega_2, mu_max].
constexpr int kInformationStates = kPlantStates + 1;
using InformationMatrix = Eigen::Matrix<double, kInformationStates, kInformationStates>;
using InformationJacobian = Eigen::Matrix<double, measurement::kN, kInformationStates>;

/// Jacobians of the estimators' discrete model at (x, mu) by forward AD (AdScalar<4>):
///   F = d[step(x, mu), mu] / d[x, mu]  (4 x 4, last row [0 0 0 1]),
///   H = d measurement(x, mu) / d[x, mu] (3 x 4).
void lineariseFrictionModel(const FrictionModel& model, const PlantState<double>& x, double mu,
                            const WheelTorques& u, const OperatingPoint& op, double dt,
                            int substeps, InformationMatrix* f, InformationJacobian* h);
/// The same at the model parameters `theta` (mu_max = theta(kMu), the stiffness scales of
/// `theta` held: known).
void lineariseFrictionModel(const FrictionModel& model, const PlantState<double>& x,
                            const ModelParameters<double>& theta, const WheelTorques& u,
                            const OperatingPoint& op, double dt, int substeps, InformationMatrix* f,
                            InformationJacobian* h);

/// Jacobians with the first P = N - 3 entries of theta unknown (mu_max, k_1, k_2 and, for
/// N = 7, the accelerometer offset b), z = [v_x, omega_1, omega_2, theta_0 .. theta_{P-1}]:
///   F = d[step(x, theta), theta_0 .. theta_{P-1}] / dz  (N x N, identity in the parameter rows),
///   H = d measurement(x, theta) / dz                  (3 x N),
/// by forward AD (AdScalar<N>) at (x, theta). Instantiated for N = 6 and 7.
template <int N>
void lineariseWithSlowUnknowns(const FrictionModel& model, const PlantState<double>& x,
                               const ModelParameters<double>& theta, const WheelTorques& u,
                               const OperatingPoint& op, double dt, int substeps,
                               Eigen::Matrix<double, N, N>* f,
                               Eigen::Matrix<double, measurement::kN, N>* h);

/// Settings of the bound.
struct InformationOptions {
  double band = 0.10;  ///< relative band of the information delay (the suite's band)
  /// Prior sigmas at t_s: "no information" (1/sigma_mu^2 = 0.01 against the >= 400 a delay
  /// needs at band 0.1 and mu_max <= 1).
  double prior_sigma_mu = 10.0;
  double prior_sigma_vx = 10.0;     ///< m/s
  double prior_sigma_omega = 30.0;  ///< rad/s
  /// Smallest noise sigma used per channel (a noise-free channel would carry infinite
  /// information): m/s^2 for a_x, rad/s for the wheel speeds.
  double noise_floor_ax = 1e-3;
  double noise_floor_omega = 1e-3;
  /// Stop a window's recursion at the information delay (the summary needs no more).
  bool stop_at_delay = true;
  /// The bound with the tyre unknown (informationDelaysUnknownTyre): prior std of each slip
  /// stiffness scale k_i at the first sample of the log (+-2 sigma = +-30 % around the truth:
  /// a tyre nobody measured, the estimators' own sigma0).
  double prior_sigma_k = 0.15;
  /// Also the accelerometer offset b an unknown constant, prior std prior_sigma_ax_offset.
  bool unknown_ax_offset = false;
  double prior_sigma_ax_offset = 0.3;  ///< m/s^2 (the estimators' sigma0)
  /// Carry what the data before a step said about the slow unknowns (k_i, b) into the step
  /// (true: they are constants of the whole log); false: they restart from their priors at
  /// every step, as mu_max and the states do.
  bool carry_slow_unknowns = true;
  /// 1/s: a random walk of each k_i, variance stiffness_random_walk dt added per sample
  /// interval (0, the default: constants; a drifting tyre, docs/information.md).
  double stiffness_random_walk = 0.0;
  void validate() const;  ///< throws std::invalid_argument naming the field
};

/// The true slip-stiffness scales [k_1, k_2] of the plant's tyres at time t relative to the
/// bound's model tyres (a tyre_schedule); an empty function means 1 for both.
using StiffnessTruth = std::function<std::array<double, 2>(double t)>;

/// sigma_CRLB(t) over one window of a log with truth.
struct InformationTrace {
  std::vector<double> t;          ///< sample times
  std::vector<double> sigma_mu;   ///< sigma_CRLB of mu_max after the sample's measurement
  std::optional<double> delay_s;  ///< information delay (nullopt: "none" in the window)
};

/// The bound over samples [begin, end) of `log` (needs truth), mu_max = `mu` constant from t_s:
/// prior at t_s, then for each sample k an update with H_k and a prediction to k+1 with F_k,
/// both at the true state (v_x, omega_i) and true loads (F_z1, F_z2) of sample k and its
/// logged torques; a sample whose Jacobians are not finite adds no information (and is held).
/// `noise` are the sensor noise sigmas. @throws std::invalid_argument without truth.
/// `stiffness` evaluates the Jacobians at the plant's true k_i(t) (known to the bound).
InformationTrace informationTrace(const FrictionModel& model, const MeasurementLog& log,
                                  std::size_t begin, std::size_t end, double t_s, double mu,
                                  const SensorChannels& noise, const InformationOptions& options,
                                  const StiffnessTruth& stiffness = {});

/// Information delay of every friction step of a log: element k - 1 for the step at
/// step_times[k - 1], windows as in computeRunMetrics (steps at or after the last sample, or
/// at or before the first, give nullopt), mu_max = the true mu_max at the first sample of the
/// window.
std::vector<std::optional<double>> informationDelays(const FrictionModel& model,
                                                     const MeasurementLog& log,
                                                     const std::vector<double>& step_times,
                                                     const SensorChannels& noise,
                                                     const InformationOptions& options,
                                                     const StiffnessTruth& stiffness = {});

/// The bound with the tyre unknown over a whole log (docs/information.md, "The tyre
/// unknown").
struct UnknownTyreInformation {
  /// Information delay per friction step, windows and "none" as informationDelays.
  std::vector<std::optional<double>> delay_s;
  /// sigma_CRLB of k_1 and k_2 carried into each step (NaN for a step that is not observable).
  std::vector<std::array<double, 2>> sigma_k_at_step;
  /// Per sample (only with keep_trace): time and sigma_CRLB of mu_max.
  std::vector<double> t, sigma_mu;
};

/// The bound with z = [v_x, omega_1, omega_2, mu_max, k_1, k_2 (, b)]: k_i (and b with
/// options.unknown_ax_offset) are unknown constants of the log (k_i a random walk with
/// options.stiffness_random_walk > 0) with priors prior_sigma_k
/// (prior_sigma_ax_offset) at its first sample, informed by every sample (update and
/// prediction as informationTrace, Jacobians lineariseWithSlowUnknowns at the true state,
/// loads, torques, mu_max of the window's first sample, k_i(t) from `stiffness`, b = 0). At the
/// first sample of each step's window mu_max and the states restart from their priors
/// (nothing learnt about them before t_s is kept: the cross-covariances with k, b are dropped),
/// while k_i and b keep their covariance (carry_slow_unknowns) or restart too. The recursion
/// runs over every sample (the next step needs the slow unknowns' information).
/// @throws std::invalid_argument without truth.
UnknownTyreInformation informationDelaysUnknownTyre(
    const FrictionModel& model, const MeasurementLog& log, const std::vector<double>& step_times,
    const SensorChannels& noise, const InformationOptions& options,
    const StiffnessTruth& stiffness = {}, bool keep_trace = false);

/// The model of the bound for a scenario: its bike, each tyre's simplified MF
/// (SimplifiedMf::fromTyre, full slip-stiffness law: the stiffness is known), the plant's
/// v_min, default FrictionModelSettings.
FrictionModel informationModel(const Scenario& scenario);
/// The plant tyres' true k_i(t) relative to informationModel's tyres: the scenario's
/// tyre_schedule LKX(t) over the constant LKX of its tyres (empty function without a
/// schedule of LKX).
StiffnessTruth informationStiffness(const Scenario& scenario);
/// The white-noise sigmas of the scenario's sensors (tone-ring wheels: their CAN quantum /
/// sqrt(12)); floors per InformationOptions are applied by informationTrace.
SensorChannels informationNoise(const Scenario& scenario);

}  // namespace motomu::harness

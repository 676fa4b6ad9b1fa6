#pragma once
/// @file two_timescale.hpp
/// The two-timescale estimator (`type: two-timescale`, docs/two_timescale.md): a fast
/// estimator of mu_max (the joint EKF or the MHE, any config) runs at every sample with the
/// slow unknowns theta_s (k_1, k_2, and where asked b, rho, c_1, c_2) taken as known; a slow
/// estimator (slow_parameters.hpp) estimates theta_s from a long window at a low rate. When a
/// slow solve finishes (synchronously, inside the update of the sample where its period
/// elapsed, after the fast update of that sample), each estimated entry whose std is at or
/// below its adoption threshold is handed to the fast estimator
/// (Estimator::setSlowParameters) for the following samples:
///   theta_s,j -> fast         when   sigma_j <= adopt_j  and  |theta_s,j - nominal_j| > z sigma_j,
///   nominal_j -> fast         when   sigma_j <= adopt_j  and  |theta_s,j - nominal_j| <= z sigma_j,
/// (z = adopt.significance; 0: every learnt value is handed on), so a stiffness the data have
/// not taught (low excitation) never moves the fast estimator, and one that the data cannot
/// tell from the presumed tyre's keeps the presumed value. A k_i whose drift between chained
/// solves is significant (adopt.drift_significance) is handed on carried forward by it
/// (AdoptionOptions::drift_significance).
/// The estimate is the fast one's, with the slow k_1, k_2 (std, learned) and errors in the
/// stiffness and error fields. Causal and deterministic.

#include <memory>
#include <string_view>
#include <utility>

#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/mhe/slow_parameters.hpp"

namespace motomu {
class ConfigMap;
}

namespace motomu::mhe {

/// Which drifts of k are carried forward (AdoptionOptions::drift_direction).
enum class DriftDirection {
  kBoth,       ///< `both`: a softening and a stiffening tyre
  kStiffening  ///< `stiffening`: only a rising k (see AdoptionOptions::drift_direction)
};

/// When the slow estimate is handed to the fast estimator (YAML `adopt:`).
struct AdoptionOptions {
  double stiffness = 0.02;      ///< `stiffness`: largest std of k_i that is adopted
  double ax_offset = 0.05;      ///< `ax_offset`: m/s^2, of b
  double radius_scale = 0.002;  ///< `radius_scale`: of rho
  double torque_scale = 0.02;   ///< `torque_scale`: of c_i
  /// `significance`: z of the test |theta_j - nominal_j| > z sigma_j that hands a learnt
  /// value on (else the nominal value); 0: no test. In [0, 10].
  double significance = 0.0;
  /// `drift_significance`: z_r of the test |r_i| > z_r sigma_r,i on the drift of k_i between
  /// chained slow solves (SlowParameterEstimate::rate); where it passes, the k_i handed on is
  /// the estimate carried to the middle of the next period,
  ///   k_i + r_i (t + period_s / 2 - t_c,i)     (t_c,i the time the estimate stands for; lead <= window_s; within k's bounds)
  /// instead of the window's k_i, which lags a warming tyre by about half a window. 0: never
  /// (the stiffness entries only). In [0, 10].
  double drift_significance = 0.0;
  /// `drift_direction`: `both`, or `stiffening` to carry only a rising k forward. The
  /// errors of the two directions differ in sign of harm: a fast model softer than the tyre
  /// over-estimates mu_max, a stiffer one under-estimates it (slower, but safe). A window's
  /// k lags a stiffening tyre on the soft side, a softening one on the stiff side; carried
  /// forward, either overshoots once the drift stops (for about a window). Carrying only a
  /// rising k keeps both the lag and the overshoot on the stiff side.
  DriftDirection drift_direction = DriftDirection::kBoth;
  /// `trend_significance`: with the slow estimator's `stiffness_trend`, z_t of the test
  /// |r_i| > z_t sigma_r,i on the in-window rate of k_i (SlowParameterEstimate::trend). Where it
  /// passes, the learnt k_i is the trend's value at the span's end (a drifting tyre, no lag);
  /// where it does not, the value at the middle of the span s,
  ///   k_m = k_i - r_i s / 2,   sigma_m^2 = sigma_k^2 + (s / 2)^2 sigma_r^2 - s cov(k_i, r_i)
  /// (about what a constant k over the window gives: a rate the data do not show moves
  /// nothing). 0: always the value at the end. In [0, 10].
  double trend_significance = 0.0;
  /// The learnt value of entry j of `est` and its std before the tests below: the estimate at
  /// the span's end, or k_m of trend_significance.
  std::pair<double, double> learnt(const SlowParameterEstimate& est, int j) const;
  /// The threshold of SlowParameters entry j.
  double threshold(int j) const;
  /// Whether a learnt entry j with this value and std is handed on as it is (true) or as its
  /// nominal value (false); only asked when sigma <= threshold(j).
  bool significant(int j, double value, double sigma) const;
  /// The value of learnt entry j of `est` handed to the fast estimator: carried forward by its
  /// drift where that is significant (drift_significance), else the learnt value (learnt())
  /// or the nominal one (significant()); `slow` gives period_s, window_s and k's bounds. Only
  /// asked when the std of learnt() is at most threshold(j).
  double handedOn(const SlowParameterEstimate& est, int j, const SlowParameterOptions& slow) const;
  /// @throws std::invalid_argument naming the field unless every threshold is in (0, 10] and
  /// significance, drift_significance and trend_significance in [0, 10].
  void validate() const;
};

/// The wrapper (registered type "two-timescale").
class TwoTimescaleEstimator final : public Estimator {
 public:
  /// @throws std::invalid_argument if fast or slow is null, the adoption options are invalid
  /// or the fast estimator cannot take the slow estimator's entries (setSlowParameters false).
  TwoTimescaleEstimator(std::unique_ptr<Estimator> fast,
                        std::unique_ptr<SlowParameterEstimator> slow, AdoptionOptions adopt);
  /// The fast update of this sample, then the slow one (a solve there applies from the next
  /// sample on); the stiffness and error fields from the slow estimate.
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "two-timescale"; }
  /// Passed on to the fast estimator (the slow one has no mu_max belief to replace).
  void inform(double t, double prior_mean, double prior_sigma) override {
    fast_->inform(t, prior_mean, prior_sigma);
  }

  const Estimator& fast() const { return *fast_; }
  const SlowParameterEstimator& slow() const { return *slow_; }
  const AdoptionOptions& adoption() const { return adopt_; }
  /// What the fast estimator runs with now (the entries adopted so far given).
  const SlowParameters& adopted() const { return adopted_; }
  long adoptions() const { return adoptions_; }  ///< slow solves that handed an entry on

 private:
  std::unique_ptr<Estimator> fast_;
  std::unique_ptr<SlowParameterEstimator> slow_;
  AdoptionOptions adopt_;
  SlowParameters adopted_;
  long adoptions_ = 0;
};

/// Reads a `type: two-timescale` config: `name`, `fast` (an estimator name -> the shipped
/// benchmarks/estimators/NAME.yaml, a .yaml path relative to the file, {use: NAME, model:
/// {...}, options: {...}}, or an inline config mapping; built by `registry` with `context`;
/// not itself two-timescale), `slow: {...}` (SlowParameterOptions, docs/two_timescale.md) and
/// `adopt: {stiffness, ax_offset, radius_scale, torque_scale, significance,
/// drift_significance, drift_direction}`. The slow estimator models the
/// bike and tyres of the fast config's `model:`. Strict; errors name file, line, key.
/// @throws InputError.
std::unique_ptr<Estimator> buildTwoTimescale(const ConfigMap& config,
                                             const EstimatorRegistry& registry,
                                             const BuildContext& context = {});

/// Registers "two-timescale" (a composite type: its fast estimator comes from the registry).
void registerTwoTimescaleEstimator(EstimatorRegistry& registry);

}  // namespace motomu::mhe

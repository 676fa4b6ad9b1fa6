#pragma once
/// @file vibration_canceller.hpp
/// Engine-order vibration removed from a_x (docs/sensors.md, "Engine-order vibration"): the
/// accelerometer of a running engine sees sinusoids at multiples o_j of the crank angle psi.
/// With the clutch engaged in one gear the crank turns r = engine_ratio times per rear-wheel
/// turn, so the rear wheel angle gives the crank angle, psi = r theta, with
///   theta(t) = theta(t_m) + omega_2,m (t - t_m),   theta(t_m) = theta(t_(m-1)) + (omega_2,(m-1) + omega_2,m) (t_m - t_(m-1)) / 2,
/// t_m the samples that carry a rear wheel speed omega_2,m (trapezoid between them, the last one
/// extrapolated). The amplitudes follow by recursive least squares (exponential forgetting,
/// memory time_constant) on the model
///   a_x,k = c_k + sum_j (A_j cos(o_j psi_k) + B_j sin(o_j psi_k)) + rest,
/// with the level c_k standing for everything slow (the manoeuvre's a_x: a ramp of 4 m/s^3
/// projects about 0.01 m/s^2 onto a 60 Hz order over the memory). At a torque step the level's
/// variance is reset, so the step in a_x does not leak into the amplitudes. The output is
///   a_x,clean,k = a_x,k - sum_j (A_j cos(o_j psi_k) + B_j sin(o_j psi_k))
/// with the amplitudes before sample k (a priori: the sample's own noise stays white); the level
/// stays in.
///
/// An unknown ratio (engine_ratio = 0, `auto`) is found from the data: the a_x differences x_n
/// (none across a torque step) against the wheel angle, Hann weights w_n,
///   P(r) = sum_j |sum_n w_n x_n exp(-i o_j r theta_n)|^2   on r in [ratio_min, ratio_max],
/// grid step a quarter of the highest order's resolution 2 pi / (o_max (theta_N - theta_1)),
/// the peak refined by a parabola through its neighbours; accepted when P(r*) is at least
/// detection x the median of P (else a_x passes as logged and the search is repeated after 5,
/// then 10, 20, 40, 80 windows). The first search runs after search_window (and 20 cycles of
/// the highest order at ratio_min), spread over the following updates (a slice of the sums per
/// sample: no update pays the whole search); until it is done a_x passes as logged. The data go
/// on being collected, and after 4 search_window the ratio is searched again within two grid
/// steps of the first (the error
/// falls as the window^(-3/2): 1 s gives about 0.1 %, too coarse for a 100 Hz order over a
/// 0.5 s memory); the fit restarts with it. With engine orders o_j and o_j' = 2 o_j both in
/// the list, r and r/2 can fit equally: either removes the same frequencies.
///
/// The fit stops (a_x passed as logged, amplitudes forgotten) while the lowest order is slower
/// than min_frequency (there it would remove the manoeuvre) or no rear wheel speed has come
/// for max_speed_age. A found ratio is given up when the fitted amplitudes' power stays below
/// 5 % of its peak over the last 10 s for two search windows (another gear: the kept ratio's
/// orders are incoherent; or the engine has stopped) and the ratio is searched again; until
/// then a_x is cleaned of about nothing. A configured ratio is never given up.

#include <Eigen/Core>
#include <complex>
#include <optional>
#include <vector>

namespace motomu {

/// Options of the engine-order canceller (YAML `alignment.vibration` of a `type: aligned` file).
struct VibrationOptions {
  /// Largest number of engine orders.
  static constexpr int kMaxOrders = 4;
  /// Engine orders (multiples of the crank frequency), each in (0, 20], 0 .. kMaxOrders;
  /// none = no cancellation.
  std::vector<double> orders;
  /// Crank revolutions per rear-wheel revolution (primary x gearbox x final drive of the gear
  /// ridden), in [0, 50]; 0 = unknown, searched in [ratio_min, ratio_max] (rule above).
  double engine_ratio = 0.0;
  double ratio_min = 3.0;   ///< lower end of the search, in (0, 50)
  double ratio_max = 16.0;  ///< upper end of the search, in (ratio_min, 50]
  /// s, in [0.1, 10]: data of one ratio search.
  double search_window = 1.0;
  /// Peak-to-median ratio of P(r) that counts as found, in [2, 1e6].
  double detection = 25.0;
  /// s, memory of the amplitude fit, in [0.01, 10]: forgetting factor exp(-dt / time_constant).
  /// The canceller is a notch of about 1 / (pi time_constant) Hz width at each order.
  double time_constant = 0.5;
  /// Hz, in [1, 500]: below this lowest-order frequency a_x is passed as logged.
  double min_frequency = 15.0;
  /// s, in (0, 1]: a rear wheel speed older than this stops the fit.
  double max_speed_age = 0.1;

  bool enabled() const { return !orders.empty(); }
  /// @throws std::invalid_argument for a value outside its range or more than kMaxOrders
  /// orders.
  void validate() const;
};

/// The canceller of one a_x stream (rule above); no allocation per sample.
class VibrationCanceller {
 public:
  /// @throws std::invalid_argument for invalid options (VibrationOptions::validate).
  explicit VibrationCanceller(VibrationOptions options);

  /// The a_x of the sample at t with the engine orders removed. omega2: the rear wheel speed
  /// of this sample, rad/s (not finite: none; the last one is held). level_step: a torque
  /// step lies between the previous sample and this one. An a_x that is not finite or beyond
  /// ax_limit is returned as given and not fitted. Times must increase (a sample at or
  /// before the previous one is returned as given).
  double filter(double t, double ax, double omega2, bool level_step, double ax_limit);

  /// Estimated amplitude sqrt(A_j^2 + B_j^2) of order j, m/s^2 (0 while not fitting).
  double amplitude(int j) const;
  /// The engine ratio in use: the configured one or the one found (0 while unknown).
  double ratio() const { return ratio_; }
  /// Whether the last sample was fitted (false: passed as logged).
  bool active() const { return active_; }
  const VibrationOptions& options() const { return options_; }

 private:
  static constexpr int kMaxParameters = 1 + 2 * VibrationOptions::kMaxOrders;
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxParameters, 1>;
  using Matrix =
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxParameters, kMaxParameters>;
  void restart();
  /// Where the ratio search stands.
  enum class SearchStage {
    kSearching,  ///< collecting for the first search (or waiting after a failed one)
    kRefining,   ///< found, collecting for the refinement
    kDone        ///< refined (or configured)
  };
  /// A search of P(r) on [lo, hi] over the samples collected when it starts, done a slice per
  /// sample (kSearchBudget candidate-sample products).
  struct SearchJob {
    bool running = false;
    bool detect = false;          ///< the peak must be detection x the median
    double lo = 0.0, step = 0.0;  ///< candidates r_k = lo + k step
    std::size_t candidates = 0, samples = 0;
    std::size_t order = 0, sample = 0;  ///< progress
  };
  /// Collects one sample for the ratio search, starts a search when its data are there and
  /// advances a running one.
  void collect(double t, double ax, bool level_step, double ax_limit);
  void startSearch(double lo, double hi, bool require_detection);
  /// One slice of the running search; its result (the peak of P, 0 if none or not detected)
  /// when it is done.
  std::optional<double> advanceSearch();
  double peakOfPower();
  void finishSearch(double t, double found);
  /// Gives a found ratio up when the fit explains no vibration any more (rule above).
  void watchForAnotherGear(double dt);
  void clearSearch();
  double lowestOrder() const;
  double highestOrder() const;

  VibrationOptions options_;
  int n_ = 1;       ///< parameters: level, then (A_j, B_j)
  Vector theta_;    ///< [c, A_1, B_1, ...]
  Matrix p_;        ///< covariance of theta (scaled: RLS)
  Vector phi_, k_;  ///< regressor and gain (preallocated)
  double ratio_ = 0.0;
  double wheel_angle_ = 0.0;       ///< theta at the last sample, rad
  double wheel_angle_base_ = 0.0;  ///< theta at the last wheel-speed value, rad
  double omega2_ = 0.0;            ///< last rear wheel speed, rad/s
  double omega2_time_ = -1e300;    ///< its time
  double last_t_ = -1e300;
  bool started_ = false;
  bool active_ = false;
  // Ratio search: a_x differences and wheel angles (capacity reserved once).
  std::vector<double> search_x_, search_angle_;
  SearchStage search_ = SearchStage::kDone;
  double coarse_step_ = 0.0;  ///< grid step of the first search
  /// Work space of the search (allocated at a search, not per sample).
  SearchJob job_;
  std::vector<double> power_, sorted_;
  std::vector<std::complex<double>> sum_;
  double search_start_ = 0.0;     ///< time of the first collected sample
  double search_after_ = -1e300;  ///< no search before this time (after a failed one)
  double retry_windows_ = 5.0;    ///< windows until the next search after a failed one
  double reference_ = 0.0;        ///< recent peak of the explained vibration power
  double lost_time_ = 0.0;        ///< s the explained power has been below kLostFraction of it
  double fit_time_ = 0.0;         ///< s since the fit (re)started
  double previous_ax_ = 0.0;      ///< a_x of the previous sample (NaN: none usable)
};

}  // namespace motomu

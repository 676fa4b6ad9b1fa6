#pragma once
/// @file full_information.hpp
/// The full-information reference estimator (`type: full-information`, docs/information.md):
/// the MHE's window NLP over every interval since the start, up to a long fixed window, solved
/// at every node. An offline reference (not real-time): it shows what the MHE's short window
/// and its arrival-cost approximation give away.
///
/// At node k with window start j = max(0, k - N), N = ceil(window_s rate):
///   min_{x_j..x_k} |x_j - a_j|^2_{P_j^-1} + sum_{i=j}^{k-1} |x_{i+1} - F(x_i, u_i)|^2_{Q^-1} + sum_{i=j}^{k} sum_{samples of i} |y - h(x)|^2_{R^-1}
/// While k <= N (the first window_s seconds, or window_s after a restart) j = 0 and (a_0, P_0)
/// is the initial prior (mu0, mu_sigma0, ...): the exact full-information problem, no
/// arrival-cost approximation. Later the data older than window_s enter only through the MHE's
/// arrival cost (option `arrival`); window_s is chosen longer than the constant-mu_max phases
/// of the suites it is used on (docs/information.md measures the difference).

#include <memory>
#include <string_view>
#include <vector>

#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/estimation/estimator_options.hpp"
#include "motomu/mhe/mhe.hpp"

namespace motomu {
class ConfigMap;
}

namespace motomu::mhe {

/// Options of the full-information estimator: the MHE's (docs/mhe.md) with the window given
/// as a duration instead of a node count.
struct FullInformationOptions {
  MheOptions mhe;  ///< every MHE option (rate 25 Hz); `horizon` is window_s rate
  /// s, the longest data span in one NLP: N = ceil(window_s rate - 1e-9) intervals (<= 500).
  double window_s = 12.0;

  FullInformationOptions();
  /// The MHE's numeric keys without `horizon`, plus window_s.
  static std::vector<NumericOption> numericOptions();
  /// Reads the `options:` mapping: the MHE's keys (horizon refused: it is window_s rate) and
  /// window_s; defaults as MheOptions but rate 25 Hz and no wall-clock budget (offline).
  /// @throws InputError (file, line, key) on a bad value or a window of more than 500 nodes.
  static FullInformationOptions fromConfig(const ConfigMap& map);
  /// The MHE options it runs with (horizon set from window_s and rate).
  /// @throws std::invalid_argument if window_s rate is outside [1, 500].
  MheOptions windowOptions() const;
};

/// The MHE with the window of FullInformationOptions; every update as MheEstimator::update.
class FullInformationEstimator : public Estimator {
 public:
  /// @throws std::invalid_argument / InputError as MheEstimator for invalid options.
  FullInformationEstimator(const EstimatorModel& model, const FullInformationOptions& options);
  ~FullInformationEstimator() override;
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "full-information"; }
  /// As MheEstimator::inform: the prior restarts the window (the data before it belong to
  /// the previous road).
  void inform(double t, double prior_mean, double prior_sigma) override;
  const MheStatistics& statistics() const;
  const FullInformationOptions& options() const { return options_; }

 private:
  FullInformationOptions options_;
  std::unique_ptr<MheEstimator> mhe_;
};

}  // namespace motomu::mhe

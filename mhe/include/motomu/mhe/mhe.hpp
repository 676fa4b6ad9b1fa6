#pragma once
/// @file mhe.hpp
/// The moving-horizon friction estimator `mhe` (docs/mhe.md): a window of the last N MHE
/// intervals (rate option, default 100 Hz) of the 1 kHz samples, states v_x, omega_1, omega_2
/// per node and mu_max (random walk per node, or constant over the window), solved by Ipopt
/// (MUMPS) through the Ipopt-free Nlp interface. Between MHE nodes every update() returns the
/// last estimate propagated by the model (cheap). No Ipopt header is included (pimpl).

#include <memory>
#include <string>
#include <string_view>

#include "motomu/mhe/motorcycle_model.hpp"
#include "motomu/mhe/moving_horizon.hpp"
#include "motomu/mhe/nlp.hpp"
#include "motomu/models/config.hpp"
#include "motomu/models/estimator.hpp"
#include "motomu/models/estimator_factory.hpp"

namespace motomu::mhe {

enum class MuModel { kRandomWalk, kConstant };

struct MheOptions {
  int horizon = 20;     ///< N, MHE intervals per full window
  double rate = 100.0;  ///< Hz, MHE node rate (the samples between nodes are all used)
  MuModel mu_model = MuModel::kRandomWalk;
  MotorcycleModelSettings model;  ///< noise, bounds, sub-steps

  // Initial prior of the first node (v_x, omega from the first sample's wheel speeds).
  double mu0 = 1.0;
  double mu_sigma0 = 0.4;
  double vx_sigma0 = 0.5;     ///< m/s
  double omega_sigma0 = 1.0;  ///< rad/s

  // Arrival cost.
  ArrivalMode arrival = ArrivalMode::kEkf;
  ArrivalMean arrival_mean = ArrivalMean::kFiltered;
  double fixed_mu_sigma = 0.3;     ///< std of the fixed arrival weight (mode fixed, fall-back)
  double fixed_vx_sigma = 0.5;     ///< m/s
  double fixed_omega_sigma = 1.0;  ///< rad/s

  double huber_delta = 0.0;  ///< > 0: Huber measurement cost with this threshold (whitened)
  HessianMode hessian = HessianMode::kGaussNewton;
  bool warm_start_duals = true;  ///< warm start: primal (false) or primal-dual (true)
  double max_gap = 0.05;         ///< s; a longer gap between samples restarts the window
  double torque_limit = 5000.0;  ///< N m; |T_i| beyond it (or non-finite): last valid T_i held
  /// m/s; below it (mean measured wheel speed) the window is stopped and mu_max held (status
  /// hold) until the bike is faster again (0 = never).
  double v_hold = 2.0;
  double ax_limit = 30.0;      ///< m/s^2; |a_x| beyond it is implausible: gated
  double omega_limit = 500.0;  ///< rad/s; |omega_i| beyond it is implausible: gated
  IpoptOptions ipopt;          ///< incl. budget_ms, the per-update wall-clock budget

  MheOptions();
  /// Throws InputError (key named) on violated cross-field rules.
  void validate(const std::string& file = "") const;
  /// Reads the `options:` mapping (docs/mhe.md lists the keys); strict: the caller's finish()
  /// rejects unknown top-level keys, the nested `ipopt:` map is finished here.
  static MheOptions fromConfig(const ConfigMap& map);
};

/// Counters over the life of an estimator (read by tests, benchmarks and docs).
struct MheStatistics {
  long solves = 0;
  long failures = 0;  ///< failed / non-finite solves
  long timeouts = 0;
  long arrival_fallbacks = 0;
  long restarts = 0;  ///< window restarts after a sample gap
  long iterations = 0;
  double solve_us = 0.0;  ///< sum of the Ipopt solve wall times
  double eval_us = 0.0;   ///< part of solve_us in the NLP evaluations (model, AD, Hessian)
};

class MheEstimator : public Estimator {
 public:
  MheEstimator(const EstimatorModel& model, const MheOptions& options);
  ~MheEstimator() override;
  Estimate update(const Sample& sample) override;
  std::string_view name() const override { return "mhe"; }
  const MheStatistics& statistics() const;
  const MheOptions& options() const { return options_; }

  struct Impl;

 private:
  MheOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motomu::mhe

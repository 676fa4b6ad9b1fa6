#pragma once
/// @file log.hpp
/// Measurement logs: what `motomu simulate` writes and `motomu estimate` replays.
/// CSV columns: t,T1,T2,ax,omega1,omega2 (what an estimator may see), then optional truth
/// columns vx,omega1_true,omega2_true,mu_max,lambda_mux,kappa1,kappa2,Fx1,Fx2,Fz1,Fz2,mu1,mu2,
/// then optional road-condition columns wet_class,water_height_mm,wet_confidence and
/// wet_water_probability.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "motomu/estimation/sample.hpp"

namespace motomu {

/// Ground truth of the plant at a sample time (never given to estimators).
struct TruthSample {
  double vx = 0, omega1 = 0, omega2 = 0;
  double mu_max = 0;      ///< true friction potential (definition in simulation.hpp)
  double lambda_mux = 1;  ///< road scaling factor in effect
  double kappa1 = 0, kappa2 = 0, fx1 = 0, fx2 = 0, fz1 = 0, fz2 = 0;
  double mu1 = 0, mu2 = 0;  ///< traction coefficients F_xi / F_zi
};

/// One road-condition report of a wetness classifier (log columns wet_class,
/// water_height_mm, wet_confidence), written on the row of the first sample at or after the
/// end of its analysis window; the other rows leave the three fields empty.
struct ConditionSample {
  std::size_t row = 0;           ///< index of that sample
  int wet_class = -1;            ///< 0 dry, 1 damp, 2 wet, 3 ponding, -1 no class
  double water_height_mm = 0.0;  ///< estimated water height, mm
  double wet_confidence = 0.0;   ///< posterior of the class, [0, 1]
  /// posterior of water of any class (1 - posterior of dry), [0, 1]; NaN when the log has no
  /// wet_water_probability column (or the field is empty)
  double wet_water_probability = std::numeric_limits<double>::quiet_NaN();
};

struct MeasurementLog {
  std::vector<Sample> samples;
  std::vector<TruthSample> truth;  ///< empty for recorded logs without truth columns
  /// Classifier reports in row order (empty: the log has no road-condition columns).
  std::vector<ConditionSample> conditions;
  bool hasTruth() const { return !truth.empty() && truth.size() == samples.size(); }
};

/// Writes the CSV (header + one row per sample, %.17g). Truth columns when present, then the
/// road-condition columns (with wet_water_probability) when `conditions` is not empty.
/// @throws std::invalid_argument for a condition row out of range or not increasing.
void writeLogCsv(const MeasurementLog& log, const std::string& path);
/// Reads a log CSV. Required columns t,T1,T2,ax,omega1,omega2 (any order, extra columns
/// ignored); truth columns read when all present; road-condition columns read when all three
/// are present (rows with an empty wet_class carry no report; wet_class must be an integer in
/// -1..3, wet_confidence in [0, 1]), wet_water_probability when present (in [0, 1] or
/// empty). Empty fields and "nan" are NaN (missing).
/// Throws InputError naming file, line and column on malformed input (missing column,
/// non-numeric field, wrong field count, non-increasing t).
MeasurementLog readLogCsv(const std::string& path);

}  // namespace motomu

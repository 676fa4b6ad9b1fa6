#pragma once
/// @file fit_data.hpp
/// Measured mu-kappa points for a Magic Formula fit (POINTS.csv).
///
/// Format (the conventions of `motomu tyre --points`): a header line of column names, then one
/// point per line, comma-separated numbers; blank lines and lines starting with '#' are
/// skipped; CRLF accepted. Columns, in any order: `Fz` (N, > 0) and `kappa` (-) required; exactly
/// one of `Fx` (N) or `mu` (= F_x/F_z); optional `gamma` (rad, default 0), `Vx` (m/s, default
/// 10; only its sign enters the MF), `P` (Pa, >= 0, default 0 = the file's INFLPRES) and
/// `weight` (> 0, default 1; the residual is multiplied by sqrt(weight)).

#include <string>
#include <vector>

namespace motomu::identification {

/// What the data column is: a force F_x (N) or the friction coefficient mu = F_x/F_z.
enum class FitTarget { kForce, kFriction };
const char* toString(FitTarget target);

struct FitPoint {
  double fz = 0.0;        ///< N
  double kappa = 0.0;     ///< longitudinal slip, ISO-W (> 0 driving)
  double gamma = 0.0;     ///< rad
  double vx = 10.0;       ///< m/s
  double pressure = 0.0;  ///< Pa, 0 = INFLPRES
  double value = 0.0;     ///< measured F_x (N) or mu, per FitData::target
  double weight = 1.0;
  int line = 0;  ///< line in the file (0 if not from a file)
};

struct FitData {
  std::string source;  ///< file name (for messages)
  FitTarget target = FitTarget::kForce;
  std::vector<FitPoint> points;
};

/// Largest load of a data point, N (10 F'_z0 of a heavy truck tyre); the fit also refuses
/// points above 10 LFZO FNOMIN of its base tyre.
constexpr double kMaxFitLoad = 1e5;
/// Largest |mu| (and |Fx| / Fz) of a data point.
constexpr double kMaxFitMu = 5.0;

/// Reads POINTS.csv. @throws InputError (file, line, column, what was expected) for a missing
/// or unknown column, both or neither of Fx and mu, a non-finite or missing value (NaN row),
/// a value outside its plausible range (Fz in (0, 1e5] N, |kappa| <= 10, |mu| <= 5,
/// |Fx| <= 5 Fz, |gamma| <= 1.5 rad, |Vx| <= 1000 m/s, P = 0 or in [1e4, 1e7] Pa, weight in
/// [1e-12, 1e12]), a wrong field count, or a file without points.
FitData readFitData(const std::string& path);
/// Same, from text; `name` is used in error messages.
FitData parseFitData(const std::string& text, const std::string& name);

}  // namespace motomu::identification

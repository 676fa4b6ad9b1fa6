#pragma once
/// @file tyre.hpp
/// TNO `.tir` property files and the Magic Formula pure longitudinal force.
///
/// Reference: H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., 2012, eqs. (4.E1)-(4.E18);
/// MF-Tyre/MF-Swift 6.1 equation manual. Conventions: ISO-W axes, kappa > 0 when driving,
/// F_x > 0 forward. No limit checks or clipping of the inputs.

#include <cmath>
#include <map>
#include <string>

namespace motomu {

enum class MfVersion { kMf52, kMf61, kMf62 };
const char* toString(MfVersion v);

/// A parsed `.tir` file: every numeric `KEY = value` (upper-cased keys, last section wins is an
/// error: duplicate keys are rejected), the string values and the line of each key.
struct TirFile {
  std::string path;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> strings;
  std::map<std::string, int> lines;  ///< line (1-based) where each key was defined
};

/// Reads a `.tir` file. Throws InputError (file, line, key, expectation) on malformed input.
TirFile readTirFile(const std::string& path);
/// Same, from text (for tests); `name` is used in error messages.
TirFile parseTirText(const std::string& text, const std::string& name);

/// Longitudinal Magic Formula coefficients and scaling factors of one tyre.
/// Missing coefficients are 0, missing scaling factors 1 (LMUV is 0: LMUX* = LMUX).
struct MfTyre {
  std::string source;  ///< file it came from
  MfVersion version = MfVersion::kMf61;
  double unloaded_radius = 0.3;
  double fnomin = 4000.0;
  double nompres = 0.0;   ///< Pa; 0 for MF 5.2 (no pressure terms)
  double inflpres = 0.0;  ///< Pa
  double longvl = 16.7;
  // Longitudinal coefficients.
  double pcx1 = 0, pdx1 = 0, pdx2 = 0, pdx3 = 0;
  double pex1 = 0, pex2 = 0, pex3 = 0, pex4 = 0;
  double pkx1 = 0, pkx2 = 0, pkx3 = 0;
  double phx1 = 0, phx2 = 0, pvx1 = 0, pvx2 = 0;
  double ppx1 = 0, ppx2 = 0, ppx3 = 0, ppx4 = 0;
  // Scaling factors that enter the pure longitudinal force.
  double lfzo = 1, lcx = 1, lmux = 1, lex = 1, lkx = 1, lhx = 1, lvx = 1;

  static MfTyre fromTir(const TirFile& tir);
  static MfTyre fromFile(const std::string& path) { return fromTir(readTirFile(path)); }
  /// Overrides a scaling factor by its `.tir` name (LMUX, LKX, LFZO, LCX, LEX, LHX, LVX).
  /// Throws std::invalid_argument naming the factor for an unknown name or a non-finite value.
  void setScaling(const std::string& name, double value);
};

/// Result of the pure longitudinal MF: force, friction coefficient mu_x = D_x/F_z and the
/// longitudinal slip stiffness K_xk = dF_x0/dkappa at kappa = 0 (before S_Hx).
template <class T>
struct LongitudinalForce {
  T fx;
  T mux;
  T kxk;
};

/// Pure longitudinal slip force F_x0(F_z, kappa, gamma, V_x, p), Pacejka (4.E1)-(4.E18).
/// `pressure` in Pa, 0 means the file's INFLPRES; ignored for MF 5.2. Templated on the scalar
/// (double, ceres::Jet, Eigen::AutoDiffScalar). Defined in tyre_impl.hpp.
template <class T>
LongitudinalForce<T> pureLongitudinalForce(const MfTyre& tyre, const T& fz, const T& kappa,
                                           const T& gamma, const T& vx, double pressure = 0.0);

/// Peak friction coefficient mu_x at load fz (camber gamma, file pressure) incl. LMUX.
double peakFriction(const MfTyre& tyre, double fz, double gamma = 0.0);

/// How the simplified MF's slip stiffness depends on load (a visible modelling choice that
/// biases estimators relative to the full MF).
enum class SlipStiffnessLaw {
  kFull,          ///< K_x = F_z (PKX1 + PKX2 dfz) exp(PKX3 dfz) LKX, as in the full MF
  kLinear,        ///< K_x = F_z (PKX1 + PKX2 dfz) LKX (drops the exp(PKX3 dfz) term)
  kProportional,  ///< K_x = F_z PKX1 LKX (constant K_x/F_z)
};

struct SimplifiedMfOptions {
  SlipStiffnessLaw stiffness_law = SlipStiffnessLaw::kFull;
  /// If true E depends on sign(kappa) via PEX4 as in the full MF; else E at kappa > 0 is used
  /// for both signs.
  bool sign_dependent_curvature = true;
  /// Load at which the load-dependent C/E coefficients are frozen; 0 means FNOMIN.
  double reference_load = 0.0;
  void validate() const;  ///< throws std::invalid_argument
};

/// Simplified Magic Formula for estimators:
///   F_x = mu_max F_z sin(C atan(B kappa - E (B kappa - atan(B kappa)))),  B = K_x / (C mu_max F_z)
/// so lowering mu_max lowers the peak while the slope at small slip, K_x, stays the same.
struct SimplifiedMf {
  double c = 1.6;
  double e_drive = 0.0;  ///< E for kappa >= 0
  double e_brake = 0.0;  ///< E for kappa < 0
  double fz0 = 4000.0;   ///< FNOMIN * LFZO
  double kx1 = 25.0, kx2 = 0.0, kx3 = 0.0, lkx = 1.0;
  SlipStiffnessLaw stiffness_law = SlipStiffnessLaw::kFull;

  /// Derives C, E and the K_x law from a full MF tyre (rule documented in tyre.cpp/README).
  static SimplifiedMf fromTyre(const MfTyre& tyre, const SimplifiedMfOptions& options = {});

  template <class T>
  T slipStiffness(const T& fz) const;
  template <class T>
  T fx(const T& fz, const T& kappa, const T& mu_max) const;
};

}  // namespace motomu

#include "motomu/models/tyre_impl.hpp"

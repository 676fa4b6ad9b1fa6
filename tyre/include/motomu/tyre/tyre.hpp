#pragma once
/// @file tyre.hpp
/// TNO `.tir` property files and the Magic Formula pure longitudinal force.
///
/// Reference: H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., 2012, eqs. (4.E1)-(4.E18);
/// MF-Tyre/MF-Swift 6.1 equation manual. Conventions: ISO-W axes, kappa > 0 when driving,
/// F_x > 0 forward. No limit checks or clipping of the inputs. docs/tyre_models.md describes
/// both models, the simplified-MF derivation rule and its measured mismatch.

#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace motomu {

enum class MfVersion { kMf52, kMf61, kMf62 };
const char* toString(MfVersion v);

/// A parsed `.tir` file: every `KEY = value` with upper-cased keys. A key may be defined only
/// once per file (a duplicate is an error naming both lines); the keys of the [UNITS] section
/// live in their own namespace and are stored as "UNITS.KEY" (the TNO files use MASS both as a
/// unit name in [UNITS] and as the tyre mass in [INERTIA]).
struct TirFile {
  std::string path;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> strings;
  std::map<std::string, int> lines;             ///< line (1-based) where each key was defined
  std::map<std::string, std::string> sections;  ///< section (without brackets) of each key
  /// Numeric tables such as [SHAPE] (`{radial width}` followed by rows of numbers), by section.
  std::map<std::string, std::vector<std::vector<double>>> tables;

  bool has(const std::string& key) const { return lines.count(key) != 0; }
  /// Line of `key`, 0 if absent.
  int lineOf(const std::string& key) const;
};

/// Parses a whole token in plain decimal notation ("1.5", "-2e-3") as a finite double; false
/// for anything else (hex "0x10", "inf", "nan", trailing text, overflow). The `.tir` reader and
/// the `--scale NAME=VALUE` options use it.
bool parseDecimalNumber(const std::string& token, double* out);

/// Reads a `.tir` file. Throws InputError (file, line, key, expectation) on malformed input.
///
/// Accepted syntax (TNO/MDI property files): `[SECTION]` headers; `KEY = value` with any spaces
/// or tabs, value a number or a quoted string ('...' or "..."), optionally followed by a `$` or
/// `!` comment; comment lines starting with `$` or `!`; blank lines; tables: a `{name name ...}`
/// header followed by rows with as many numbers; LF or CRLF line ends; a leading UTF-8 BOM.
/// Everything else (a key before the first section, an unquoted word as value, an unterminated
/// string, a bad key name, a duplicate key, a table row of the wrong width) is rejected.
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

  /// Version from FITTYP: 6 or 21 -> MF 5.2, 61 -> MF 6.1, 62 -> MF 6.2; without FITTYP a file
  /// with PROPERTY_FILE_FORMAT = 'PAC2002' is MF 5.2, any other file is an error. Required:
  /// FNOMIN > 0, UNLOADED_RADIUS > 0; for MF 6.1/6.2 NOMPRES > 0 whenever a PPX coefficient is
  /// non-zero (INFLPRES defaults to NOMPRES). MF 5.2 files keep nompres = 0 (no pressure
  /// terms). [UNITS], when present, must be SI (meter, newton, radian(s), kg, second). LMUV,
  /// when present, must be 0 (speed-dependent friction decay is not modelled). Every number
  /// that enters F_x0 must lie in its plausible range (docs/tyre_models.md, e.g. PKX1 in
  /// [0.1, 1000], LMUX in [1e-3, 10]) and firstNonFiniteOutput() must be empty. Throws
  /// InputError naming file, line and key.
  static MfTyre fromTir(const TirFile& tir);
  static MfTyre fromFile(const std::string& path) { return fromTir(readTirFile(path)); }
  /// Overrides a scaling factor by its `.tir` name (LMUX, LKX, LFZO, LCX, LEX, LHX, LVX;
  /// case-insensitive). Throws std::invalid_argument naming the factor for an unknown name, a
  /// value outside the factor's plausible range (the same as in fromTir) or a value that makes
  /// firstNonFiniteOutput() non-empty (the tyre is then unchanged).
  void setScaling(const std::string& name, double value);
  /// Value of a scaling factor by name (same names as setScaling).
  double scaling(const std::string& name) const;
  /// Evaluates F_x0, mu_x and K_xk of pureLongitudinalForce on a grid: F_z in
  /// {0, 0.05, 0.25, 0.5, 1, 2, 5, 10} F'_z0 (F'_z0 = LFZO FNOMIN), kappa in [-1, 1] (step
  /// 0.05), gamma in {0, 0.3} rad, V_x = 20 m/s, pressure INFLPRES. Returns the first point where
  /// one of them is not finite ("F_z = ..., kappa = ...: F_x0 = nan"), empty if all are finite.
  /// fromTir and setScaling refuse a tyre for which it is not empty.
  std::string firstNonFiniteOutput() const;
  /// True if any of PPX1-PPX4 is non-zero.
  bool hasPressureTerms() const { return ppx1 != 0 || ppx2 != 0 || ppx3 != 0 || ppx4 != 0; }
};

/// The inflation pressure actually used for `pressure` (Pa): `pressure` if > 0, else INFLPRES.
/// For MF 5.2 (and tyres without NOMPRES) it has no effect on the force.
double effectivePressure(const MfTyre& tyre, double pressure);
/// dpi = (p - NOMPRES) / NOMPRES (4.E2b) with p = effectivePressure(); 0 for MF 5.2 and for a
/// tyre without NOMPRES (then it has no PPX terms, see MfTyre::fromTir).
double pressureIncrement(const MfTyre& tyre, double pressure);

/// epsilon_x of (4.E16): B_x = K_xk / (C_x D_x + epsilon_x sgn(D_x)).
constexpr double kMfEpsilonX = 1e-6;

/// Result of the pure longitudinal MF: force, friction coefficient mu_x = D_x/F_z and the
/// longitudinal slip stiffness K_xk (4.E15), the slope dF_x0/dkappa at kappa_x = 0 (i.e. at
/// kappa = -S_Hx), up to the epsilon_x of (4.E16).
template <class T>
struct LongitudinalForce {
  T fx;
  T mux;
  T kxk;
};

/// Pure longitudinal slip force F_x0(F_z, kappa, gamma, V_x, p), Pacejka (4.E1)-(4.E18).
/// `pressure` in Pa, 0 means the file's INFLPRES; ignored for MF 5.2. Templated on the scalar
/// (double, ceres::Jet, Eigen::AutoDiffScalar). Defined in tyre_impl.hpp.
///
/// Conventions (same as MFeval / MF-Tyre): LMUV = 0, so lambda*_mux = lambda'_mux = LMUX
/// (4.E7, 4.E8 with A_mu = 1); zeta_1 = 1 (no turn slip); sgn(D_x) = +1 for D_x >= 0 in (4.E16)
/// so F_z = 0 gives B_x = 0 and F_x0 = 0 instead of 0/0; sgn(kappa_x) = +1 for kappa_x >= 0 in
/// (4.E14) (the value and slope at kappa_x = 0 do not depend on it). For V_x < 0 (rolling
/// backwards) the whole force, S_Vx included, changes sign: F_x0(V_x < 0) = -F_x0(V_x >= 0),
/// as MF-Tyre 6.1 and MFeval do for backward speed. No clipping (E_x > 1 is used as is).
template <class T>
LongitudinalForce<T> pureLongitudinalForce(const MfTyre& tyre, const T& fz, const T& kappa,
                                           const T& gamma, const T& vx, double pressure = 0.0);

/// The same F_x0 with the coefficients and scaling factors taken from `coefficients`: any struct
/// with MfTyre's coefficient fields (pcx1, pdx1-3, pex1-4, pkx1-3, phx1-2, pvx1-2, ppx1-4, lfzo,
/// lcx, lmux, lex, lkx, lhx, lvx), all of one scalar type S (MfTyre itself with S = double, or
/// AD scalars to differentiate F_x0 with respect to the coefficients, as the identification
/// does). T must be S or accept S in arithmetic (T = S = AD, or S = double). `fnomin` is
/// FNOMIN, `dpi` the pressure increment (pressureIncrement()). pureLongitudinalForce() calls it
/// with the tyre's own fields, so there is one implementation of (4.E1)-(4.E18).
template <class T, class Coefficients>
LongitudinalForce<T> pureLongitudinalForceWith(const Coefficients& coefficients, double fnomin,
                                               double dpi, const T& fz, const T& kappa,
                                               const T& gamma, const T& vx);

/// Friction coefficient mu_x = D_x/F_z (4.E13) at load fz (camber gamma, file pressure) incl.
/// LMUX. For C_x > 1 the peak of F_x0 is mu_x F_z + S_Vx.
double peakFriction(const MfTyre& tyre, double fz, double gamma = 0.0);

/// The friction potential mu_max at lambda = 1 (mu_ref, docs/plant.md): the mean peak friction
/// of the two tyres at their static loads, each at LMUX = 1 whatever its file carries:
///   mu_ref = (mu_x,front(F_z1,static) + mu_x,rear(F_z2,static)) / 2,  LMUX = 1.
double referenceFriction(const MfTyre& front, const MfTyre& rear, double static_load_front,
                         double static_load_rear);

/// How the simplified MF's slip stiffness depends on load (a visible modelling choice that
/// biases estimators relative to the full MF).
enum class SlipStiffnessLaw {
  kFull,          ///< K_x = F_z (PKX1 + PKX2 dfz) exp(PKX3 dfz) LKX, as in the full MF
  kLinear,        ///< K_x = F_z (PKX1 + PKX2 dfz) LKX (drops the exp(PKX3 dfz) term)
  kProportional,  ///< K_x = F_z PKX1 LKX (constant K_x/F_z)
};
const char* toString(SlipStiffnessLaw law);

struct SimplifiedMfOptions {
  SlipStiffnessLaw stiffness_law = SlipStiffnessLaw::kFull;
  /// If true E depends on sign(kappa) via PEX4 as in the full MF; else E at kappa > 0 is used
  /// for both signs.
  bool sign_dependent_curvature = true;
  /// Load at which the load-dependent E coefficients are frozen; 0 means FNOMIN * LFZO.
  double reference_load = 0.0;
  void validate() const;  ///< throws std::invalid_argument
};

/// Simplified Magic Formula for estimators:
///   F_x = mu_max F_z sin(C atan(B kappa - E (B kappa - atan(B kappa)))),
///   B = K_x / (C mu_max F_z + epsilon_x sgn(mu_max F_z))
/// so lowering mu_max lowers the peak while the slope at small slip, K_x, stays the same.
/// (epsilon_x = 1e-6 N as in the full MF keeps F_z = 0 or mu_max = 0 finite: F_x = 0.)
struct SimplifiedMf {
  double c = 1.6;
  double e_drive = 0.0;  ///< E for kappa >= 0
  double e_brake = 0.0;  ///< E for kappa < 0
  double fz0 = 4000.0;   ///< FNOMIN * LFZO
  /// K_x law coefficients: PKX1, PKX2 times the pressure factor (1 + PPX1 dpi + PPX2 dpi^2) at
  /// the file's INFLPRES, and PKX3.
  double kx1 = 25.0, kx2 = 0.0, kx3 = 0.0, lkx = 1.0;
  SlipStiffnessLaw stiffness_law = SlipStiffnessLaw::kFull;
  bool e_limited = false;  ///< true if an E from the rule exceeded 1 and was set to 1

  /// Derives the simplified MF from a full MF tyre by this rule (docs/tyre_models.md):
  ///  - C = PCX1 LCX (4.E11); it must satisfy 1 < C < 2 so that the peak mu_max F_z is reached
  ///    (sin(C atan(.)) attains 1) and the force keeps its sign at large slip; otherwise
  ///    InputError (file, key PCX1).
  ///  - E_drive/brake = (PEX1 + PEX2 dfz_r + PEX3 dfz_r^2)(1 -/+ PEX4) LEX (4.E14) at the
  ///    reference load F_r (options.reference_load, default FNOMIN LFZO),
  ///    dfz_r = (F_r - F_z0')/F_z0'; E_brake = E_drive if !sign_dependent_curvature. The MF
  ///    requires E <= 1 (for E > 1 the curve bends back, Pacejka 4.E14 note): a larger value is
  ///    set to 1 and `e_limited` records it.
  ///  - K_x(F_z) per options.stiffness_law with PKX1-3, LKX and the pressure factor at INFLPRES.
  ///  - mu_max replaces mu_x(F_z): the load dependence PDX2, the camber term PDX3 and the shifts
  ///    S_Hx, S_Vx are dropped. With mu_max = mu_x(F_r) the simplified MF equals the full MF
  ///    at F_z = F_r, gamma = 0, if S_Hx = S_Vx = 0 (law kFull).
  static SimplifiedMf fromTyre(const MfTyre& tyre, const SimplifiedMfOptions& options = {});

  /// K_x(F_z) per stiffness_law (N per unit slip).
  template <class T>
  T slipStiffness(const T& fz) const;
  /// F_x(F_z, kappa, mu_max).
  template <class T>
  T fx(const T& fz, const T& kappa, const T& mu_max) const;
  /// F_x(F_z, kappa, mu_max) with the slip stiffness scaled, K_x -> k K_x (B -> k B): the
  /// slope at small slip is k K_x, the peak mu_max F_z is unchanged. k = 1 is fx().
  template <class T>
  T fx(const T& fz, const T& kappa, const T& mu_max, const T& stiffness_scale) const;
};

/// SimplifiedMf::fx with the shape coefficients taken from `coefficients`: any struct with
/// SimplifiedMf's fields c, e_drive, e_brake, fz0, kx1, kx2, kx3, lkx, stiffness_law, where c, e_*
/// and kx* may be AD scalars (to differentiate F_x with respect to them, as fitting the
/// simplified MF does) and T accepts them in arithmetic. SimplifiedMf::fx calls it with its own
/// fields: one implementation.
template <class T, class Coefficients>
T simplifiedMfForce(const Coefficients& coefficients, const T& fz, const T& kappa, const T& mu_max);
/// simplifiedMfForce with K_x scaled by `stiffness_scale` (B = k K_x / (C mu_max F_z + eps)).
template <class T, class Coefficients>
T simplifiedMfForce(const Coefficients& coefficients, const T& fz, const T& kappa, const T& mu_max,
                    const T& stiffness_scale);

}  // namespace motomu

#include "motomu/tyre/tyre_impl.hpp"

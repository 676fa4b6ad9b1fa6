#pragma once
/// @file mf_parameters.hpp
/// The longitudinal Magic Formula parameters that `fitMagicFormula` can identify: their `.tir`
/// names, what part of the curve they shape (which decides the data they need, see
/// docs/identification.md "Identifiability"), their load dependence and physical bounds.

#include <string>
#include <vector>

#include "motomu/tyre/tyre.hpp"

namespace motomu::identification {

/// Every coefficient and scaling factor of the pure longitudinal force F_x0 (4.E1)-(4.E18).
enum class MfParameter {
  kPcx1,
  kPdx1,
  kPdx2,
  kPdx3,
  kPex1,
  kPex2,
  kPex3,
  kPex4,
  kPkx1,
  kPkx2,
  kPkx3,
  kPhx1,
  kPhx2,
  kPvx1,
  kPvx2,
  kPpx1,
  kPpx2,
  kPpx3,
  kPpx4,
  kLfzo,
  kLcx,
  kLmux,
  kLex,
  kLkx,
  kLhx,
  kLvx,
};
constexpr int kMfParameterCount = 26;

/// The part of the curve a parameter shapes; decides which points identify it.
enum class CurveRole {
  kPeak,             ///< D_x = mu_x F_z: needs points near or past the peak
  kStiffness,        ///< K_xk, the slope at small slip: needs small-slip points
  kShape,            ///< C_x: needs points near or past the peak
  kCurvature,        ///< E_x: needs points away from the linear part
  kHorizontalShift,  ///< S_Hx: needs small-slip points
  kVerticalShift,    ///< S_Vx: needs small-slip points
  kReferenceLoad,    ///< LFZO: every load dependence; needs two loads
};

/// What enters the parameter's influence besides the slip.
enum class ParameterDependence {
  kNone,
  kLoadLinear,         ///< multiplies dfz: needs the role's points at >= 2 loads
  kLoadQuadratic,      ///< multiplies dfz^2: needs >= 3 loads
  kSlipSign,           ///< PEX4 (1 - PEX4 sgn kappa_x): needs the role's points at both slip signs
  kCamber,             ///< PDX3 (gamma^2): needs >= 2 camber magnitudes
  kPressureLinear,     ///< PPX1, PPX3 (dpi): needs >= 2 pressures
  kPressureQuadratic,  ///< PPX2, PPX4 (dpi^2): needs >= 3 pressures
};

struct MfParameterInfo {
  MfParameter id;
  const char* name;     ///< `.tir` key, upper case
  const char* section;  ///< `.tir` section a new key is written to
  CurveRole role;
  ParameterDependence dependence;
  double lower, upper;  ///< default physical bounds (docs/identification.md)
  const char* meaning;
};

/// All 26 parameters in MfParameter order.
const std::vector<MfParameterInfo>& mfParameters();
const MfParameterInfo& info(MfParameter p);
/// The parameter of a `.tir` name (case-insensitive); nullptr if it is not one of mfParameters().
const MfParameterInfo* findMfParameter(const std::string& name);
/// "PCX1, PDX1, ..., LVX" (for error messages).
std::string mfParameterNames();

/// The coefficients and scaling factors of F_x0 as scalars of type S, with MfTyre's field names
/// so that pureLongitudinalForceWith() evaluates them (S = an AD scalar for exact gradients).
template <class S>
struct MfCoefficients {
  S pcx1, pdx1, pdx2, pdx3, pex1, pex2, pex3, pex4, pkx1, pkx2, pkx3;
  S phx1, phx2, pvx1, pvx2, ppx1, ppx2, ppx3, ppx4;
  S lfzo, lcx, lmux, lex, lkx, lhx, lvx;

  /// The field of parameter p.
  S& operator[](MfParameter p) { return this->*member(p); }
  const S& operator[](MfParameter p) const { return this->*member(p); }

  /// Pointer to the field of parameter p.
  static S MfCoefficients::*member(MfParameter p) {
    static S MfCoefficients::*const kFields[kMfParameterCount] = {
        &MfCoefficients::pcx1, &MfCoefficients::pdx1, &MfCoefficients::pdx2, &MfCoefficients::pdx3,
        &MfCoefficients::pex1, &MfCoefficients::pex2, &MfCoefficients::pex3, &MfCoefficients::pex4,
        &MfCoefficients::pkx1, &MfCoefficients::pkx2, &MfCoefficients::pkx3, &MfCoefficients::phx1,
        &MfCoefficients::phx2, &MfCoefficients::pvx1, &MfCoefficients::pvx2, &MfCoefficients::ppx1,
        &MfCoefficients::ppx2, &MfCoefficients::ppx3, &MfCoefficients::ppx4, &MfCoefficients::lfzo,
        &MfCoefficients::lcx,  &MfCoefficients::lmux, &MfCoefficients::lex,  &MfCoefficients::lkx,
        &MfCoefficients::lhx,  &MfCoefficients::lvx,
    };
    return kFields[static_cast<int>(p)];
  }
};

/// Value of parameter p in a tyre.
double parameterValue(const MfTyre& tyre, MfParameter p);
/// Sets parameter p of a tyre. @throws std::invalid_argument for LFZO <= 0 or a non-finite value.
void setParameterValue(MfTyre& tyre, MfParameter p, double value);

}  // namespace motomu::identification

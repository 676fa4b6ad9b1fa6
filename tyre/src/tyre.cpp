/// @file tyre.cpp
/// Pressure helpers, peak friction and the simplified-MF derivation rule (docs/tyre_models.md).
#include "motomu/tyre/tyre.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "motomu/core/error.hpp"
#include "motomu/tyre/tyre_impl.hpp"

namespace motomu {

const char* toString(SlipStiffnessLaw law) {
  switch (law) {
    case SlipStiffnessLaw::kFull:
      return "full";
    case SlipStiffnessLaw::kLinear:
      return "linear";
    case SlipStiffnessLaw::kProportional:
      return "proportional";
  }
  return "?";
}

double effectivePressure(const MfTyre& tyre, double pressure) {
  return pressure > 0 ? pressure : tyre.inflpres;
}

double pressureIncrement(const MfTyre& tyre, double pressure) {
  if (tyre.version == MfVersion::kMf52 || !(tyre.nompres > 0)) return 0.0;
  return (effectivePressure(tyre, pressure) - tyre.nompres) / tyre.nompres;  // (4.E2b)
}

double peakFriction(const MfTyre& tyre, double fz, double gamma) {
  return pureLongitudinalForce<double>(tyre, fz, 0.0, gamma, 1.0, 0.0).mux;
}

double referenceFriction(const MfTyre& front, const MfTyre& rear, double static_load_front,
                         double static_load_rear) {
  MfTyre f1 = front, r1 = rear;
  f1.setScaling("LMUX", 1.0);
  r1.setScaling("LMUX", 1.0);
  return 0.5 * (peakFriction(f1, static_load_front) + peakFriction(r1, static_load_rear));
}

std::string MfTyre::firstNonFiniteOutput() const {
  const double fz0 = lfzo * fnomin;
  if (!std::isfinite(fz0) || !(fz0 > 0)) return "F'_z0 = LFZO FNOMIN is not a positive number";
  for (double load : {0.0, 0.05, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0}) {
    for (double gamma : {0.0, 0.3}) {
      for (int k = -20; k <= 20; ++k) {
        const double fz = load * fz0, kappa = 0.05 * k;
        const auto r = pureLongitudinalForce<double>(*this, fz, kappa, gamma, 20.0, 0.0);
        const char* bad = !std::isfinite(r.fx)    ? "F_x0"
                          : !std::isfinite(r.mux) ? "mu_x"
                          : !std::isfinite(r.kxk) ? "K_xk"
                                                  : nullptr;
        if (bad) {
          std::ostringstream msg;
          msg << bad << " = "
              << (bad[0] == 'F'   ? r.fx
                  : bad[0] == 'm' ? r.mux
                                  : r.kxk)
              << " at F_z = " << fz << " N, kappa = " << kappa << ", gamma = " << gamma
              << " rad (check the coefficients and scaling factors)";
          return msg.str();
        }
      }
    }
  }
  return "";
}

void SimplifiedMfOptions::validate() const {
  if (!std::isfinite(reference_load) || reference_load < 0)
    throw std::invalid_argument(
        "simplified_mf.reference_load: expected a finite load >= 0 N (0 = FNOMIN)");
}

SimplifiedMf SimplifiedMf::fromTyre(const MfTyre& tyre, const SimplifiedMfOptions& options) {
  options.validate();
  SimplifiedMf s;
  s.c = tyre.pcx1 * tyre.lcx;  // C = PCX1 LCX (4.E11)
  if (!(s.c > 1.0 && s.c < 2.0)) {
    std::ostringstream msg;
    msg << "simplified MF needs 1 < C = PCX1 LCX < 2 (so the peak mu_max F_z is reached and "
           "the force keeps its sign at large slip), got C = "
        << s.c;
    throw InputError(tyre.source, 0, "PCX1", msg.str());
  }
  s.fz0 = tyre.fnomin * tyre.lfzo;
  const double f_ref = options.reference_load > 0 ? options.reference_load : s.fz0;
  const double dfz = (f_ref - s.fz0) / s.fz0;
  const double e0 = (tyre.pex1 + tyre.pex2 * dfz + tyre.pex3 * dfz * dfz) * tyre.lex;  // (4.E14)
  s.e_drive = e0 * (1.0 - tyre.pex4);
  s.e_brake = options.sign_dependent_curvature ? e0 * (1.0 + tyre.pex4) : s.e_drive;
  if (s.e_drive > 1.0) {
    s.e_drive = 1.0;
    s.e_limited = true;
  }
  if (s.e_brake > 1.0) {
    s.e_brake = 1.0;
    s.e_limited = true;
  }
  const double dpi = pressureIncrement(tyre, 0.0);
  const double pfac = 1.0 + tyre.ppx1 * dpi + tyre.ppx2 * dpi * dpi;  // pressure part of (4.E15)
  s.kx1 = tyre.pkx1 * pfac;
  s.kx2 = tyre.pkx2 * pfac;
  s.kx3 = tyre.pkx3;
  s.lkx = tyre.lkx;
  s.stiffness_law = options.stiffness_law;
  return s;
}

}  // namespace motomu

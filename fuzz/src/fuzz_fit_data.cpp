/// @file fuzz_fit_data.cpp
/// The fit data reader (parseFitData: the text of POINTS.csv of `motomu fit`; readFitData only
/// reads the file into it). Only InputError may leave it.
/// Accepted points lie in the documented ranges (Fz in (0, kMaxFitLoad] N, |kappa| <= 10,
/// |mu| <= kMaxFitMu or |Fx| <= kMaxFitMu Fz, |gamma| <= 1.5, |Vx| <= 1000, P = 0 or in
/// [1e4, 1e7] Pa, weight in [1e-12, 1e12]) on increasing lines; for them the shipped rear
/// tyre's model values and the fit's residuals and Jacobian (MfResiduals: LMUX, LKX, PKX1,
/// PDX1, PEX1 at the file's values) are finite.
#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/identification/fit_data.hpp"
#include "motomu/identification/mf_fit.hpp"
#include "motomu/identification/mf_parameters.hpp"
#include "motomu/tyre/tyre.hpp"

namespace mi = motomu::identification;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const motomu::MfTyre tyre =
      motomu::MfTyre::fromFile(std::string(MOTOMU_SOURCE_DIR) + "/data/tyres/rear_180_55_ZR17.tir");
  mi::FitData fit;
  try {
    fit = mi::parseFitData(std::string(reinterpret_cast<const char*>(data), size), "fuzz.csv");
  } catch (const motomu::InputError&) {
    return 0;
  }
  if (fit.points.empty()) std::abort();
  int line = 0;
  for (const mi::FitPoint& p : fit.points) {
    if (!(p.line > line)) std::abort();
    line = p.line;
    if (!(p.fz > 0 && p.fz <= mi::kMaxFitLoad)) std::abort();
    if (!(std::abs(p.kappa) <= 10 && std::abs(p.gamma) <= 1.5 && std::abs(p.vx) <= 1000))
      std::abort();
    if (!(p.pressure == 0 || (p.pressure >= 1e4 && p.pressure <= 1e7))) std::abort();
    if (!(p.weight >= 1e-12 && p.weight <= 1e12)) std::abort();
    const double mu = fit.target == mi::FitTarget::kFriction ? p.value : p.value / p.fz;
    if (!(std::abs(mu) <= mi::kMaxFitMu)) std::abort();
  }
  const Eigen::VectorXd y = mi::modelValues(tyre, fit);
  if (!y.allFinite()) std::abort();
  std::vector<mi::MfParameter> ids;
  for (const char* name : {"LMUX", "LKX", "PKX1", "PDX1", "PEX1"})
    ids.push_back(mi::findMfParameter(name)->id);
  const mi::MfResiduals residuals(tyre, fit, ids);
  Eigen::VectorXd theta(static_cast<Eigen::Index>(ids.size()));
  for (std::size_t j = 0; j < ids.size(); ++j)
    theta(static_cast<Eigen::Index>(j)) = mi::parameterValue(tyre, ids[j]);
  Eigen::VectorXd r;
  Eigen::MatrixXd jac;
  residuals.evaluate(theta, r, &jac);
  if (!r.allFinite() || !jac.allFinite()) std::abort();
  return 0;
}

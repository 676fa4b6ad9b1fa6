#pragma once
/// @file bike_simplified_fit.hpp
/// The simplified MF fitted at estimator construction (`model: {simplified_mf: fit}`): the
/// routine of `motomu fit --simplified` (simplified_fit.hpp) over load-slip points derived
/// from the bike's geometry and the tyres' full MF instead of a simulated scenario
/// (docs/identification.md, "Fitted at construction").
///
/// The points are those of the paper's sawtooth without its dynamics: on a bike whose front
/// wheel brakes and whose rear wheel drives, a ramp of the excited wheel i climbs from 0 to the
/// end-of-ramp friction use
///   mu_i,end = min(e lambda mu_peak,i(F_zi), margin mu_limit,i),
///   mu_limit,1 = a/h (stoppie), mu_limit,2 = b/h (wheelie),
/// at the quasi-static loads of the ground force S = F_x1 + F_x2 - F_roll (motorcycle.hpp,
/// loadsFromGroundForce):
///   braking: F_x1 = -mu_1 F_z1,  F_z1 = (m g b + F_roll h) / (p - mu_1 h)
///   driving: F_x2 =  mu_2 F_z2,  F_z2 = (m g a - F_roll h) / (p - mu_2 h)
/// while the other wheel rolls free (F_xj = -I_j a_x / r_j^2, a_x = S / m, load m g - F_zi).
/// Each point's slip solves F_x0(F_z, kappa; LMUX = lambda) = F_x on the branch through
/// kappa = 0. The friction reference is the estimators' definition, mu_ref =
/// referenceFriction() at the static loads (tyre.hpp).

#include <string>
#include <vector>

#include "motomu/estimation/estimator_model.hpp"
#include "motomu/identification/simplified_fit.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu::identification {

/// The grid of ramps the points come from.
struct BikeSlipGridOptions {
  /// Friction scales lambda (LMUX) of the ramps: lambda_points values evenly spaced from
  /// lambda_min to lambda_max (one value: lambda_min). Default 0.2 (the low-grip schedules'
  /// lowest level) to 1.0 (the tyre files' grip).
  double lambda_min = 0.2, lambda_max = 1.0;
  int lambda_points = 9;
  /// e: the end-of-ramp friction use as a fraction of the tyre's peak, in (0, 1). Default the
  /// paper's 0.8 (the excitation the goals are scored at).
  double excitation = 0.8;
  /// Points per ramp, at s = 1/n, 2/n, ..., 1 of the end-of-ramp friction use (the sawtooth's
  /// linear torque ramp); each ramp adds as many free-rolling points of the other wheel.
  int ramp_points = 40;
  /// The end-of-ramp target is capped at margin times the stoppie / wheelie limit
  /// (SawtoothOptions::wheelie_margin).
  double wheelie_margin = 0.95;
  /// @throws std::invalid_argument naming the first bad field.
  void validate() const;
};

/// The load-slip points of wheel 1 (front) or 2 (rear) on `bike` with these tyres (both tyres
/// enter: the loads depend on the excited tyre's force). Unreachable targets (beyond the MF's
/// peak) are left out.
/// @throws std::invalid_argument for a wheel other than 1, 2 or invalid options.
std::vector<VisitedPoint> bikeSlipPoints(const BikeParameters& bike, const MfTyre& front,
                                         const MfTyre& rear, int wheel,
                                         const BikeSlipGridOptions& options = {});

/// mu_ref of the bike and tyres: referenceFriction() at the static loads.
double bikeReferenceFriction(const BikeParameters& bike, const MfTyre& front, const MfTyre& rear);

/// The fitted simplified MFs of `request` with each fit's SimplifiedFitResult.
struct BikeSimplifiedFit {
  SimplifiedMfFitOutcome outcome;
  /// One result (same_tyres) or front and rear.
  std::vector<SimplifiedFitResult> results;
};

/// Fits as `motomu fit --simplified` does (start SimplifiedMf::fromTyre with the request's law;
/// same_tyres: one MF from the rear tyre to both wheels' points, else each tyre to its own
/// wheel's) over bikeSlipPoints. Deterministic.
/// @throws InputError for tyres whose points cannot be made (no reachable point).
BikeSimplifiedFit fitSimplifiedMfForBike(const SimplifiedMfFitRequest& request,
                                         const BikeSlipGridOptions& grid = {},
                                         const SimplifiedFitOptions& fit = {});

/// A SimplifiedMfFitter (estimator_model.hpp) running fitSimplifiedMfForBike with the default
/// options, with a process-wide cache keyed by everything the fit reads (the bike's fields;
/// each tyre's version, FNOMIN, pressures and every F_x0 coefficient and scaling factor of
/// mfParameters(); same_tyres; the law): a suite fits each bike and tyres once per process.
/// Thread-safe.
SimplifiedMfFitter cachedSimplifiedMfFitter();

/// Fits the cached fitter has run in this process (the cache's misses).
int cachedSimplifiedMfFits();

}  // namespace motomu::identification

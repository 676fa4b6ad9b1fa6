/// @file bike_simplified_fit.cpp
/// The simplified MF fitted at estimator construction over the bike's own loads and slips.
#include "motomu/identification/bike_simplified_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>

#include "motomu/core/error.hpp"
#include "motomu/identification/mf_parameters.hpp"

namespace motomu::identification {

void BikeSlipGridOptions::validate() const {
  if (!(lambda_min > 0 && lambda_max >= lambda_min && lambda_max <= 10.0))
    throw std::invalid_argument("bike slip grid: expected 0 < lambda_min <= lambda_max <= 10");
  if (lambda_points < 1) throw std::invalid_argument("bike slip grid: lambda_points < 1");
  if (lambda_points > 1 && !(lambda_max > lambda_min))
    throw std::invalid_argument("bike slip grid: lambda_points > 1 needs lambda_max > lambda_min");
  if (!(excitation > 0 && excitation < 1))
    throw std::invalid_argument("bike slip grid: expected an excitation in (0, 1)");
  if (ramp_points < 1) throw std::invalid_argument("bike slip grid: ramp_points < 1");
  if (!(wheelie_margin > 0 && wheelie_margin <= 1))
    throw std::invalid_argument("bike slip grid: expected a wheelie_margin in (0, 1]");
}

namespace {

/// Speed of the slip evaluations (the pure longitudinal MF uses it for its sign only).
constexpr double kEvaluationSpeed = 10.0;

double force(const MfTyre& tyre, double fz, double kappa) {
  return pureLongitudinalForce<double>(tyre, fz, kappa, 0.0, kEvaluationSpeed).fx;
}

/// The slip with F_x0(F_z, kappa) = target on the branch through kappa = 0: steps away from 0
/// towards the target until it is passed (then bisection) or the force turns (the peak: the
/// target is unreachable, false).
bool solveSlip(const MfTyre& tyre, double fz, double target, double* kappa) {
  constexpr double kStep = 0.002;  // well below the ~0.1 slip of the peak
  constexpr int kMaxSteps = 1000;  // |kappa| <= 2
  double a = 0.0, fa = force(tyre, fz, a);
  if (fa == target) {
    *kappa = a;
    return true;
  }
  const double dir = target > fa ? 1.0 : -1.0;
  for (int i = 1; i <= kMaxSteps; ++i) {
    const double b = dir * kStep * i, fb = force(tyre, fz, b);
    if (dir * (fb - fa) <= 0) return false;  // past the peak without reaching the target
    if (dir * (fb - target) >= 0) {
      // Bisection on [a, b] (kappa a short of the target, b at or beyond it).
      double lo = a, hi = b;
      for (int k = 0; k < 60 && std::abs(hi - lo) > 1e-12; ++k) {
        const double mid = 0.5 * (lo + hi);
        (dir * (force(tyre, fz, mid) - target) >= 0 ? hi : lo) = mid;
      }
      *kappa = 0.5 * (lo + hi);
      return true;
    }
    a = b;
    fa = fb;
  }
  return false;
}

}  // namespace

double bikeReferenceFriction(const BikeParameters& bike, const MfTyre& front, const MfTyre& rear) {
  const WheelLoads<double> w = loadsFromGroundForce(bike, 0.0);
  return referenceFriction(front, rear, w.front, w.rear);
}

std::vector<VisitedPoint> bikeSlipPoints(const BikeParameters& bike, const MfTyre& front,
                                         const MfTyre& rear, int wheel,
                                         const BikeSlipGridOptions& options) {
  if (wheel != 1 && wheel != 2) throw std::invalid_argument("bikeSlipPoints: wheel must be 1 or 2");
  options.validate();
  const double m = bike.mass, g = bike.gravity, p = bike.wheelbase, h = bike.cg_height;
  const double a = bike.cgToFront(), b = bike.cg_to_rear;
  const double f_roll = bike.rolling_resistance * m * g;
  std::vector<VisitedPoint> out;
  for (int l = 0; l < options.lambda_points; ++l) {
    const double lambda = options.lambda_points == 1
                              ? options.lambda_min
                              : options.lambda_min + (options.lambda_max - options.lambda_min) * l /
                                                         (options.lambda_points - 1);
    MfTyre f = front, r = rear;
    f.lmux = lambda;
    r.lmux = lambda;
    // Both ramps at this lambda: 1 = the front brakes, 2 = the rear drives.
    for (int excited = 1; excited <= 2; ++excited) {
      const MfTyre& tyre = excited == 1 ? f : r;
      const double limit = options.wheelie_margin * (excited == 1 ? a / h : b / h);
      // Loads at friction use mu of the excited wheel (quasi-static pitch balance).
      const auto excitedLoad = [&](double mu) {
        return excited == 1 ? (m * g * b + f_roll * h) / (p - mu * h)
                            : (m * g * a - f_roll * h) / (p - mu * h);
      };
      // End of ramp: mu_end = min(e lambda mu_peak(F_z(mu_end)), cap), a fixed point (the peak
      // friction changes slowly with load).
      double mu_end = std::min(options.excitation * peakFriction(tyre, excitedLoad(0.0)), limit);
      for (int it = 0; it < 50; ++it) {
        const double next =
            std::min(options.excitation * peakFriction(tyre, excitedLoad(mu_end)), limit);
        const bool done = std::abs(next - mu_end) < 1e-12;
        mu_end = next;
        if (done) break;
      }
      for (int j = 1; j <= options.ramp_points; ++j) {
        const double mu = mu_end * j / options.ramp_points;
        const double fz_i = excitedLoad(mu);
        const double fx_i = excited == 1 ? -mu * fz_i : mu * fz_i;
        const double ax = (fx_i - f_roll) / m;
        if (excited == wheel) {
          double kappa = 0.0;
          if (solveSlip(tyre, fz_i, fx_i, &kappa)) out.push_back({fz_i, kappa, lambda});
        } else {
          // The other wheel rolls free: its spin follows a_x.
          const double inertia = wheel == 1 ? bike.inertia_front : bike.inertia_rear;
          const double radius = wheel == 1 ? bike.radius_front : bike.radius_rear;
          const double fz_j = m * g - fz_i;
          double kappa = 0.0;
          if (fz_j > 0 &&
              solveSlip(wheel == 1 ? f : r, fz_j, -inertia * ax / (radius * radius), &kappa)) {
            out.push_back({fz_j, kappa, lambda});
          }
        }
      }
    }
  }
  return out;
}

namespace {

std::string describeResult(const char* what, const SimplifiedFitResult& r) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%s %d points, |mu error| rms %.4f -> %.4f", what, r.points,
                r.rms_before, r.rms_after);
  return buf;
}

}  // namespace

BikeSimplifiedFit fitSimplifiedMfForBike(const SimplifiedMfFitRequest& request,
                                         const BikeSlipGridOptions& grid,
                                         const SimplifiedFitOptions& fit) {
  const double mu_ref = bikeReferenceFriction(request.bike, request.front, request.rear);
  SimplifiedFitSet front{request.front.source.empty() ? "front" : request.front.source,
                         request.front, mu_ref,
                         bikeSlipPoints(request.bike, request.front, request.rear, 1, grid)};
  SimplifiedFitSet rear{request.rear.source.empty() ? "rear" : request.rear.source, request.rear,
                        mu_ref, bikeSlipPoints(request.bike, request.front, request.rear, 2, grid)};
  for (const SimplifiedFitSet* s : {&front, &rear}) {
    if (s->points.empty())
      throw InputError(s->name, 0, "", "no reachable load-slip point for the simplified MF fit");
  }
  SimplifiedMfOptions start_options;
  start_options.stiffness_law = request.stiffness_law;
  BikeSimplifiedFit out;
  if (request.same_tyres) {
    const SimplifiedFitResult r =
        fitSimplifiedMf(SimplifiedMf::fromTyre(request.rear, start_options), {front, rear}, fit);
    out.results = {r};
    out.outcome.front = r.fitted;
    out.outcome.rear = r.fitted;
    out.outcome.summary = describeResult("both wheels:", r);
  } else {
    const SimplifiedFitResult rf =
        fitSimplifiedMf(SimplifiedMf::fromTyre(request.front, start_options), {front}, fit);
    const SimplifiedFitResult rr =
        fitSimplifiedMf(SimplifiedMf::fromTyre(request.rear, start_options), {rear}, fit);
    out.results = {rf, rr};
    out.outcome.front = rf.fitted;
    out.outcome.rear = rr.fitted;
    out.outcome.summary = describeResult("front", rf) + "; " + describeResult("rear", rr);
  }
  return out;
}

namespace {

/// Everything the fit reads, as bytes: the bike's fields, each tyre's version, FNOMIN and
/// pressures and every coefficient and scaling factor of F_x0 (mfParameters()), the tyre
/// choice and the stiffness law. Equal keys give equal fits (the fit is deterministic).
std::string cacheKey(const SimplifiedMfFitRequest& request) {
  std::string key;
  const auto add = [&key](double v) {
    char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    key.append(bytes, sizeof v);
  };
  key += request.same_tyres ? 'S' : 'O';
  key += static_cast<char>('0' + static_cast<int>(request.stiffness_law));
  const BikeParameters& b = request.bike;
  for (double v : {b.mass, b.wheelbase, b.cg_to_rear, b.cg_height, b.inertia_front, b.inertia_rear,
                   b.radius_front, b.radius_rear, b.drag_area, b.air_density, b.rolling_resistance,
                   b.gravity}) {
    add(v);
  }
  for (const MfTyre* t : {&request.front, &request.rear}) {
    key += static_cast<char>('0' + static_cast<int>(t->version));
    for (double v : {t->fnomin, t->nompres, t->inflpres}) add(v);
    for (const MfParameterInfo& p : mfParameters()) add(parameterValue(*t, p.id));
  }
  return key;
}

std::mutex cache_mutex;
std::map<std::string, SimplifiedMfFitOutcome> cache;
int cache_misses = 0;

}  // namespace

SimplifiedMfFitter cachedSimplifiedMfFitter() {
  return [](const SimplifiedMfFitRequest& request) {
    const std::string key = cacheKey(request);
    {
      const std::lock_guard<std::mutex> lock(cache_mutex);
      if (auto it = cache.find(key); it != cache.end()) return it->second;
    }
    SimplifiedMfFitOutcome outcome = fitSimplifiedMfForBike(request).outcome;
    const std::lock_guard<std::mutex> lock(cache_mutex);
    ++cache_misses;
    return cache.emplace(key, std::move(outcome)).first->second;
  };
}

int cachedSimplifiedMfFits() {
  const std::lock_guard<std::mutex> lock(cache_mutex);
  return cache_misses;
}

}  // namespace motomu::identification

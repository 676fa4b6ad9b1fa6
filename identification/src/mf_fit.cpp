/// @file mf_fit.cpp
/// Magic Formula identification: AD residual Jacobian, multi-start / global fitting,
/// Gauss-Newton covariance, identifiability rules (docs/identification.md).
#include "motomu/identification/mf_fit.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unsupported/Eigen/AutoDiff>

#include "motomu/core/covariance.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/statistics.hpp"

namespace motomu::identification {

namespace {

const char* kOptions = "fit options";

using Derivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 32, 1>;
using Ad = Eigen::AutoDiffScalar<Derivatives>;
static_assert(kMfParameterCount <= 32, "derivative vector too small");

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

/// ln Gamma via std::lgamma; regularised incomplete beta I_x(a, b) by Lentz's continued fraction.
double incompleteBeta(double a, double b, double x) {
  if (x <= 0) return 0.0;
  if (x >= 1) return 1.0;
  if (x > (a + 1) / (a + b + 2)) return 1.0 - incompleteBeta(b, a, 1.0 - x);
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) +
                                a * std::log(x) + b * std::log(1.0 - x)) /
                       a;
  const double tiny = 1e-300;
  double f = 1.0, c = 1.0, d = 0.0;
  for (int i = 0; i <= 400; ++i) {
    const int mm = i / 2;
    double num_i;
    if (i == 0) {
      num_i = 1.0;
    } else if (i % 2 == 0) {
      num_i = mm * (b - mm) * x / ((a + 2.0 * mm - 1.0) * (a + 2.0 * mm));
    } else {
      num_i = -((a + mm) * (a + b + mm) * x) / ((a + 2.0 * mm) * (a + 2.0 * mm + 1.0));
    }
    d = 1.0 + num_i * d;
    if (std::abs(d) < tiny) d = tiny;
    d = 1.0 / d;
    c = 1.0 + num_i / c;
    if (std::abs(c) < tiny) c = tiny;
    const double cd = c * d;
    f *= cd;
    if (std::abs(1.0 - cd) < 1e-15) break;
  }
  return front * (f - 1.0);
}

/// P(T <= t) for Student's t with `dof` degrees of freedom, t >= 0.
double studentTCdf(double t, int dof) {
  const double v = dof;
  return 1.0 - 0.5 * incompleteBeta(0.5 * v, 0.5, v / (v + t * t));
}

/// Number of clusters of values (sorted, a new cluster when the gap exceeds tol).
int distinctCount(std::vector<double> v, double tol) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  int count = 1;
  double last = v.front();
  for (double x : v) {
    if (x - last > tol) ++count;
    last = x;
  }
  return count;
}

/// Where a point lies on the fitted curve (at its own load, camber, pressure and slip sign).
struct PointRegion {
  bool small_slip = false;  ///< before the peak, |F_x - F_x(0)| <= 50 % of the peak
  bool curved = false;      ///< |F_x| >= 50 % of the peak, or past it
  bool near_peak = false;   ///< |F_x| >= 90 % of the peak, or past it
};

std::vector<PointRegion> classify(const MfTyre& t, const FitData& data) {
  std::map<std::tuple<double, double, double, int>, std::pair<double, double>> peaks;
  std::vector<PointRegion> out;
  for (const FitPoint& p : data.points) {
    const auto force = [&](double k) {
      return pureLongitudinalForce<double>(t, p.fz, k, p.gamma, p.vx, p.pressure).fx;
    };
    const double f0 = force(0.0);
    const int sign = p.kappa >= 0 ? 1 : -1;
    const auto key = std::make_tuple(p.fz, p.gamma, p.pressure, sign);
    auto it = peaks.find(key);
    if (it == peaks.end()) {
      double best = 0.0, at = 0.0;
      for (int g = 0; g <= 120; ++g) {  // kappa = 1e-4 ... 1 (log grid, 8 % steps)
        const double k = sign * std::pow(10.0, -4.0 + g / 30.0);
        const double f = std::abs(force(k) - f0);
        if (f > best) best = f, at = k;
      }
      it = peaks.emplace(key, std::make_pair(at, best)).first;
    }
    const double kappa_peak = it->second.first, peak = it->second.second;
    const double rel = peak > 0 ? std::abs(force(p.kappa) - f0) / peak : 0.0;
    const bool past = std::abs(p.kappa) >= std::abs(kappa_peak);
    PointRegion r;
    r.small_slip = !past && rel <= 0.5;
    r.curved = past || rel >= 0.5;
    r.near_peak = past || rel >= 0.9;
    out.push_back(r);
  }
  return out;
}

[[noreturn]] void notIdentifiable(const FitData& data, const std::string& name,
                                  const std::string& why) {
  throw InputError(data.source, 0, name, "not identifiable from these points: " + why);
}

/// Structural rules that do not depend on the fit (pressure terms need pressures, ...).
void checkStructure(const MfTyre& base, const FitData& data, const std::vector<MfParameter>& ids) {
  for (MfParameter id : ids) {
    const MfParameterInfo& in = info(id);
    const bool pressure = in.dependence == ParameterDependence::kPressureLinear ||
                          in.dependence == ParameterDependence::kPressureQuadratic;
    if (pressure && base.version == MfVersion::kMf52)
      notIdentifiable(data, in.name, "an MF 5.2 tyre has no pressure terms");
    if (pressure && !(base.nompres > 0))
      notIdentifiable(data, in.name, "the base file has no NOMPRES, so pressure does not enter");
  }
}

/// Data-coverage rules on the fitted curve (docs/identification.md, "Identifiability").
void checkCoverage(const MfTyre& base, const MfTyre& fitted, const FitData& data,
                   const std::vector<MfParameter>& ids) {
  // The regions on the fitted curve, with the shifts of the base: a fitted shift cannot move
  // points into the region that would identify it.
  MfTyre curve = fitted;
  for (MfParameter s : {MfParameter::kPhx1, MfParameter::kPhx2, MfParameter::kLhx,
                        MfParameter::kPvx1, MfParameter::kPvx2, MfParameter::kLvx})
    setParameterValue(curve, s, parameterValue(base, s));
  const std::vector<PointRegion> regions = classify(curve, data);
  const double fz0 = fitted.fnomin * fitted.lfzo;
  for (MfParameter id : ids) {
    const MfParameterInfo& in = info(id);
    std::vector<const FitPoint*> q;
    const char* region = "";
    for (std::size_t i = 0; i < data.points.size(); ++i) {
      bool ok = true;
      switch (in.role) {
        case CurveRole::kPeak:
        case CurveRole::kShape:
          ok = regions[i].near_peak;
          region = "near or past the peak (|F_x| >= 90 % of the peak)";
          break;
        case CurveRole::kCurvature:
          ok = regions[i].curved;
          region = "outside the linear part (|F_x| >= 50 % of the peak, or past it)";
          break;
        case CurveRole::kStiffness:
        case CurveRole::kHorizontalShift:
        case CurveRole::kVerticalShift:
          ok = regions[i].small_slip;
          region = "at small slip (before the peak, |F_x| <= 50 % of the peak)";
          break;
        case CurveRole::kReferenceLoad:
          region = "";
          break;
      }
      if (ok) q.push_back(&data.points[i]);
    }
    if (q.size() < 3)
      notIdentifiable(data, in.name,
                      std::string(in.meaning) + " needs at least 3 points " + region + ", got " +
                          std::to_string(q.size()));
    std::vector<double> loads, cambers, pressures;
    int positive = 0, negative = 0;
    for (const FitPoint* p : q) {
      loads.push_back(p->fz);
      cambers.push_back(std::abs(p->gamma));
      pressures.push_back(effectivePressure(fitted, p->pressure));
      (p->kappa >= 0 ? positive : negative)++;
    }
    const int nl = distinctCount(loads, 0.05 * fz0);
    const std::string where = in.role == CurveRole::kReferenceLoad ? "" : std::string(" ") + region;
    switch (in.dependence) {
      case ParameterDependence::kNone:
        break;
      case ParameterDependence::kLoadLinear:
      case ParameterDependence::kLoadQuadratic: {
        const int need = in.dependence == ParameterDependence::kLoadLinear ? 2 : 3;
        if (nl < need)
          notIdentifiable(data, in.name,
                          std::string(in.meaning) + " is load-dependent: it needs points" + where +
                              " at >= " + std::to_string(need) +
                              " loads differing by >= 5 % of F'z0 = " + num(fz0) + " N, got " +
                              std::to_string(nl) + " (e.g. F_z = " + num(loads.front()) + " N)");
        break;
      }
      case ParameterDependence::kSlipSign:
        if (positive < 3 || negative < 3)
          notIdentifiable(data, in.name,
                          std::string(in.meaning) + " needs >= 3 points" + where +
                              " for each slip sign, got " + std::to_string(positive) +
                              " driving and " + std::to_string(negative) + " braking");
        break;
      case ParameterDependence::kCamber:
        if (distinctCount(cambers, 0.01) < 2)
          notIdentifiable(data, in.name,
                          std::string(in.meaning) + " needs points" + where +
                              " at >= 2 camber magnitudes differing by >= 0.01 rad");
        break;
      case ParameterDependence::kPressureLinear:
      case ParameterDependence::kPressureQuadratic: {
        const int need = in.dependence == ParameterDependence::kPressureLinear ? 2 : 3;
        if (distinctCount(pressures, 0.01 * fitted.nompres) < need)
          notIdentifiable(data, in.name,
                          std::string(in.meaning) + " needs points" + where + " at >= " +
                              std::to_string(need) + " pressures differing by >= 1 % of NOMPRES");
        break;
      }
    }
  }
}

struct StartPoint {
  Eigen::VectorXd x;
};

}  // namespace

MfResiduals::MfResiduals(const MfTyre& base, const FitData& data,
                         std::vector<MfParameter> parameters)
    : base_(base), data_(data), ids_(std::move(parameters)) {
  for (const FitPoint& p : data_.points) {
    dpi_.push_back(pressureIncrement(base_, p.pressure));
    sqrt_w_.push_back(std::sqrt(p.weight));
    scale_.push_back(data_.target == FitTarget::kFriction ? 1.0 / p.fz : 1.0);
  }
}

MfTyre MfResiduals::tyreAt(const Eigen::VectorXd& x) const {
  MfTyre t = base_;
  for (std::size_t j = 0; j < ids_.size(); ++j) setParameterValue(t, ids_[j], x(j));
  return t;
}

void MfResiduals::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r,
                           Eigen::MatrixXd* jacobian) const {
  const std::size_t m = data_.points.size();
  r.resize(static_cast<Eigen::Index>(m));
  if (!jacobian) {
    const MfTyre t = tyreAt(x);
    for (std::size_t i = 0; i < m; ++i) {
      const FitPoint& p = data_.points[i];
      const double y =
          pureLongitudinalForceWith(t, t.fnomin, dpi_[i], p.fz, p.kappa, p.gamma, p.vx).fx;
      r(i) = sqrt_w_[i] * (y * scale_[i] - p.value);
    }
    return;
  }
  const int n = parameterCount();
  jacobian->resize(static_cast<Eigen::Index>(m), n);
  const Derivatives zero = Derivatives::Zero(n);
  MfCoefficients<Ad> c;
  for (int k = 0; k < kMfParameterCount; ++k) {
    const auto id = static_cast<MfParameter>(k);
    c[id] = Ad(parameterValue(base_, id), zero);
  }
  for (int j = 0; j < n; ++j) c[ids_[j]] = Ad(x(j), n, j);
  for (std::size_t i = 0; i < m; ++i) {
    const FitPoint& p = data_.points[i];
    const Ad fz(p.fz, zero), kappa(p.kappa, zero), gamma(p.gamma, zero), vx(p.vx, zero);
    const Ad y = pureLongitudinalForceWith(c, base_.fnomin, dpi_[i], fz, kappa, gamma, vx).fx;
    const double s = sqrt_w_[i] * scale_[i];
    r(i) = sqrt_w_[i] * (y.value() * scale_[i] - p.value);
    jacobian->row(static_cast<Eigen::Index>(i)) = s * y.derivatives().transpose();
  }
}

double studentTQuantile(double q, int dof) {
  if (!(q > 0.5 && q < 1.0) || dof < 1)
    throw std::invalid_argument("studentTQuantile: expected 0.5 < q < 1 and dof >= 1");
  double lo = 0.0, hi = 1.0;
  while (studentTCdf(hi, dof) < q) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (studentTCdf(mid, dof) < q ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

void MfFitOptions::validate() const {
  if (parameters.empty())
    throw InputError(kOptions, 0, "parameters",
                     "expected at least one parameter to fit (" + mfParameterNames() + ")");
  std::set<std::string> seen;
  for (const std::string& p : parameters) {
    const MfParameterInfo* in = findMfParameter(p);
    if (!in)
      throw InputError(kOptions, 0, "parameters " + p,
                       "unknown parameter: expected one of " + mfParameterNames());
    if (!seen.insert(in->name).second)
      throw InputError(kOptions, 0, "parameters " + p,
                       "listed twice: expected each parameter once");
  }
  for (const auto& [name, b] : bounds) {
    const MfParameterInfo* in = findMfParameter(name);
    if (!in || !seen.count(in->name))
      throw InputError(
          kOptions, 0,
          "bounds " + name, "a bound for a parameter that is not fitted (fitted: " + [&] {
            std::string s;
            for (const std::string& p : seen) s += (s.empty() ? "" : ", ") + p;
            return s;
          }() + ")");
    if (!std::isfinite(b.first) || !std::isfinite(b.second))
      throw InputError(kOptions, 0, "bounds " + name, "expected finite bounds");
    if (!(b.first < b.second))
      throw InputError(kOptions, 0, "bounds " + name,
                       "contradictory bounds: expected lower < upper, got [" + num(b.first) + ", " +
                           num(b.second) + "]");
    if (in->id == MfParameter::kLfzo && !(b.first > 0))
      throw InputError(kOptions, 0, "bounds " + name, "LFZO needs a lower bound > 0");
  }
  if (starts < 1) throw InputError(kOptions, 0, "starts", "expected at least 1 start");
  if (!(huber_delta >= 0) || !std::isfinite(huber_delta))
    throw InputError(kOptions, 0, "huber_delta", "expected a finite value >= 0 (0 = automatic)");
  if (max_iterations < 1)
    throw InputError(kOptions, 0, "max_iterations", "expected at least 1 iteration");
  if (global_evaluations < 0)
    throw InputError(kOptions, 0, "global_evaluations", "expected >= 0 (0 = automatic)");
  if (!(correlation_warning > 0 && correlation_warning <= 1))
    throw InputError(kOptions, 0, "correlation_warning", "expected a value in (0, 1]");
  if (!(min_eigenvalue_ratio >= 0 && min_eigenvalue_ratio < 1))
    throw InputError(kOptions, 0, "min_eigenvalue_ratio", "expected a value in [0, 1)");
}

Eigen::VectorXd modelValues(const MfTyre& tyre, const FitData& data) {
  Eigen::VectorXd y(static_cast<Eigen::Index>(data.points.size()));
  for (std::size_t i = 0; i < data.points.size(); ++i) {
    const FitPoint& p = data.points[i];
    const double fx =
        pureLongitudinalForce<double>(tyre, p.fz, p.kappa, p.gamma, p.vx, p.pressure).fx;
    y(static_cast<Eigen::Index>(i)) = data.target == FitTarget::kFriction ? fx / p.fz : fx;
  }
  return y;
}

MfFitResult fitMagicFormula(const MfTyre& base, const FitData& data, const MfFitOptions& options) {
  options.validate();
  std::vector<MfParameter> ids;
  for (const std::string& p : options.parameters) ids.push_back(findMfParameter(p)->id);
  const int n = static_cast<int>(ids.size());
  const int m = static_cast<int>(data.points.size());
  if (m < n + 1)
    throw InputError(data.source, 0, "",
                     "expected more points than fitted parameters (" + std::to_string(n) +
                         "), got " + std::to_string(m));
  checkStructure(base, data, ids);
  // The loads the tyre model is valid for (docs/tyre_models.md): at most 10 F'_z0.
  const double fz_max = 10.0 * base.fnomin * base.lfzo;
  for (const FitPoint& p : data.points) {
    if (p.fz <= fz_max) continue;
    char msg[160];
    std::snprintf(msg, sizeof msg,
                  "expected a load in (0, %.6g] N (10 LFZO FNOMIN of the base tyre), got %.12g",
                  fz_max, p.fz);
    throw InputError(data.source, p.line, "Fz", msg);
  }

  Eigen::VectorXd lower(n), upper(n), x0(n);
  for (int j = 0; j < n; ++j) {
    const MfParameterInfo& in = info(ids[j]);
    lower(j) = in.lower;
    upper(j) = in.upper;
    auto it = options.bounds.find(in.name);
    if (it == options.bounds.end()) {
      for (const auto& [k, b] : options.bounds) {
        if (findMfParameter(k)->id == ids[j]) it = options.bounds.find(k);
      }
    }
    if (it != options.bounds.end()) lower(j) = it->second.first, upper(j) = it->second.second;
    x0(j) = std::clamp(parameterValue(base, ids[j]), lower(j), upper(j));
  }

  const MfResiduals problem(base, data, ids);
  MfFitResult result;
  result.target = data.target;
  result.points = m;
  result.loss = options.loss;

  LocalSolveOptions local;
  local.algorithm = options.local;
  local.max_iterations = options.max_iterations;
  local.loss.function = LossFunction::kSquared;

  // Stage 1: squared loss, multi-start or global + local polish.
  SolveResult best;
  best.cost = std::numeric_limits<double>::infinity();
  int iterations = 0, evaluations = 0, runs = 0;
  std::string algorithm;
  if (options.global == GlobalAlgorithm::kNone) {
    std::mt19937_64 rng(options.seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int s = 0; s < options.starts; ++s) {
      Eigen::VectorXd start = x0;
      if (s > 0) {
        for (int j = 0; j < n; ++j) start(j) = lower(j) + (upper(j) - lower(j)) * u01(rng);
      }
      const SolveResult r = solveLocal(problem, start, lower, upper, local);
      iterations += r.iterations;
      evaluations += r.evaluations;
      ++runs;
      if (r.cost < best.cost) best = r;
    }
    algorithm = std::string(toString(options.local)) + ", " + std::to_string(options.starts) +
                (options.starts == 1 ? " start" : " starts");
  } else {
    GlobalSolveOptions g;
    g.algorithm = options.global;
    g.loss = local.loss;
    g.seed = options.seed;
    g.max_evaluations = options.global_evaluations > 0 ? options.global_evaluations : 500 * n;
    const SolveResult gr = solveGlobal(problem, lower, upper, g);
    iterations += gr.iterations;
    evaluations += gr.evaluations;
    best = solveLocal(problem, gr.x, lower, upper, local);
    iterations += best.iterations;
    evaluations += best.evaluations;
    runs = 1;
    // The local fit from the start values as well: the global stage's budget can end in a
    // worse basin (e.g. a shape factor at its bound); the better of the two is kept.
    const SolveResult from_start = solveLocal(problem, x0, lower, upper, local);
    iterations += from_start.iterations;
    evaluations += from_start.evaluations;
    ++runs;
    const bool start_better = from_start.cost < best.cost;
    if (start_better) best = from_start;
    algorithm = std::string(toString(options.global)) + " (" + gr.status + ") + " +
                toString(options.local) +
                (start_better ? " (kept: the local fit from the start values)"
                              : " (kept: the global stage's polish)");
  }

  // No start reached a finite cost (only data far outside the model's range can do this; the
  // reader's ranges keep it out): an error, never a fit from an unset point.
  if (best.x.size() != n || !std::isfinite(best.cost)) {
    throw InputError(data.source, 0, "",
                     "no start of the fit reached a finite cost: the points are outside what "
                     "the Magic Formula can fit");
  }

  // Stage 2 (Huber): threshold from the robust scale of the squared-loss residuals.
  Eigen::VectorXd r(m);
  Eigen::MatrixXd jac;
  Loss loss;
  loss.function = options.loss;
  if (options.loss == LossFunction::kHuber) {
    // delta = 1.345 x the robust scale 1.4826 median|r|, re-estimated from the Huber fit's own
    // residuals until it changes by < 1 % (at most 5 rounds): the squared fit's residuals are
    // inflated by the very outliers the loss should ignore.
    const auto robustDelta = [&](const Eigen::VectorXd& x) {
      problem.evaluate(x, r, nullptr);
      std::vector<double> a(r.data(), r.data() + m);
      for (double& v : a) v = std::abs(v);
      return std::max(1.345 * 1.4826 * median(a).value_or(0.0), 1e-12);
    };
    double delta = options.huber_delta > 0 ? options.huber_delta : robustDelta(best.x);
    for (int round = 0; round < 5; ++round) {
      loss.delta = delta;
      local.loss = loss;
      best = solveLocal(problem, best.x, lower, upper, local);
      iterations += best.iterations;
      evaluations += best.evaluations;
      ++runs;
      if (options.huber_delta > 0) break;
      const double next = robustDelta(best.x);
      if (std::abs(next - delta) <= 0.01 * delta) break;
      delta = next;
    }
    algorithm += ", then Huber";
    result.huber_delta = delta;
  }

  const Eigen::VectorXd x = best.x;
  result.tyre = problem.tyreAt(x);
  result.iterations = iterations;
  result.evaluations = evaluations;
  result.starts = runs;
  result.algorithm = algorithm;
  result.status = best.status;
  problem.evaluate(x, r, &jac);
  result.cost = 0.0;
  double psi2 = 0.0, dpsi = 0.0;
  for (int i = 0; i < m; ++i) {
    result.cost += loss.rho(r(i));
    psi2 += loss.psi(r(i)) * loss.psi(r(i));
    dpsi += loss.psiDerivative(r(i));
  }
  const Eigen::VectorXd y = modelValues(result.tyre, data);
  double sse = 0.0;
  for (int i = 0; i < m; ++i) sse += std::pow(y(i) - data.points[i].value, 2);
  result.rmse = std::sqrt(sse / m);

  // Identifiability: data coverage on the fitted curve, then the rank of J^T J.
  checkCoverage(base, result.tyre, data, ids);
  const Eigen::MatrixXd jtj = jac.transpose() * jac;
  Eigen::VectorXd d(n);
  for (int j = 0; j < n; ++j) {
    if (!(jtj(j, j) > 0))
      notIdentifiable(data, info(ids[j]).name, "no point depends on it (zero Jacobian column)");
    d(j) = 1.0 / std::sqrt(jtj(j, j));
  }
  const Eigen::MatrixXd scaled = d.asDiagonal() * jtj * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(scaled);
  const double ratio = eig.eigenvalues()(0) / eig.eigenvalues()(n - 1);
  result.min_eigenvalue_ratio = ratio;
  if (!(ratio >= options.min_eigenvalue_ratio)) {
    const Eigen::VectorXd v = eig.eigenvectors().col(0);
    std::vector<int> order(n);
    for (int j = 0; j < n; ++j) order[j] = j;
    std::sort(order.begin(), order.end(),
              [&](int a, int b) { return std::abs(v(a)) > std::abs(v(b)); });
    std::string names;
    for (int j : order) {
      if (std::abs(v(j)) >= 0.2)
        names += (names.empty() ? "" : ", ") + std::string(info(ids[j]).name);
    }
    notIdentifiable(data, info(ids[order[0]]).name,
                    "the points cannot separate " + names +
                        " (they act almost only through a common combination: smallest/largest "
                        "eigenvalue of the column-scaled J^T J = " +
                        num(ratio) + " < " + num(options.min_eigenvalue_ratio) +
                        "); fix all but one of them or add points that separate them");
  }

  // Gauss-Newton covariance (J^T J)^{-1} = D A^{-1} D, A the column-scaled matrix.
  const int dof = m - n;
  const double s2 = options.loss == LossFunction::kSquared
                        ? r.squaredNorm() / dof
                        : (psi2 / dof) / std::pow(std::max(dpsi, 1.0) / m, 2);
  result.residual_scale = std::sqrt(s2);
  const Eigen::MatrixXd a_inv = scaled.llt().solve(Eigen::MatrixXd::Identity(n, n));
  Eigen::MatrixXd cov = s2 * (d.asDiagonal() * a_inv * d.asDiagonal());
  symmetrize(cov);
  result.covariance = cov;
  result.correlation.resize(n, n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k)
      result.correlation(j, k) = cov(j, k) / std::sqrt(cov(j, j) * cov(k, k));
  }
  result.t_quantile = studentTQuantile(0.975, dof);
  for (int j = 0; j < n; ++j) {
    FittedParameter fp;
    fp.id = ids[j];
    fp.name = info(ids[j]).name;
    fp.start = x0(j);
    fp.value = x(j);
    fp.lower = lower(j);
    fp.upper = upper(j);
    fp.std_error = std::sqrt(cov(j, j));
    // The interval of a bounded parameter stays inside its bounds (at a bound it is one-sided).
    fp.ci95_lower = std::max(lower(j), x(j) - result.t_quantile * fp.std_error);
    fp.ci95_upper = std::min(upper(j), x(j) + result.t_quantile * fp.std_error);
    const double tol = 1e-9 * (upper(j) - lower(j));
    fp.at_bound = x(j) <= lower(j) + tol || x(j) >= upper(j) - tol;
    if (fp.at_bound)
      result.warnings.push_back(fp.name + " is at its bound " +
                                num(x(j) <= lower(j) + tol ? lower(j) : upper(j)) +
                                ": the optimum may lie outside, the interval is only indicative");
    result.parameters.push_back(fp);
  }
  for (int j = 0; j < n; ++j) {
    for (int k = j + 1; k < n; ++k) {
      const double rho = result.correlation(j, k);
      if (std::abs(rho) > options.correlation_warning)
        result.warnings.push_back(result.parameters[j].name + " and " + result.parameters[k].name +
                                  " are correlated (rho = " + num(rho) + ", |rho| > " +
                                  num(options.correlation_warning) +
                                  "): many combinations fit almost equally well");
    }
  }
  return result;
}

}  // namespace motomu::identification

/// @file simplified_fit.cpp
/// The estimators' simplified MF fitted to the full MF over visited loads and slips.
#include "motomu/identification/simplified_fit.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <unsupported/Eigen/AutoDiff>

#include "motomu/core/error.hpp"
#include "motomu/log/log.hpp"

namespace motomu::identification {

const char* toString(SimplifiedParameter p) {
  switch (p) {
    case SimplifiedParameter::kC:
      return "c";
    case SimplifiedParameter::kEDrive:
      return "e_drive";
    case SimplifiedParameter::kEBrake:
      return "e_brake";
    case SimplifiedParameter::kKx1:
      return "kx1";
    case SimplifiedParameter::kKx2:
      return "kx2";
    case SimplifiedParameter::kKx3:
      return "kx3";
  }
  return "?";
}

std::optional<SimplifiedParameter> simplifiedParameterFromString(std::string_view name) {
  for (const SimplifiedParameter p :
       {SimplifiedParameter::kC, SimplifiedParameter::kEDrive, SimplifiedParameter::kEBrake,
        SimplifiedParameter::kKx1, SimplifiedParameter::kKx2, SimplifiedParameter::kKx3}) {
    if (name == toString(p)) return p;
  }
  return std::nullopt;
}

void SimplifiedFitOptions::validate() const {
  if (parameters.empty())
    throw std::invalid_argument("simplified fit: expected at least one parameter");
  std::set<SimplifiedParameter> seen(parameters.begin(), parameters.end());
  if (seen.size() != parameters.size())
    throw std::invalid_argument("simplified fit: a parameter is listed twice");
  if (!(c_lower < c_upper && e_lower < e_upper && kx1_lower < kx1_upper && kx2_lower < kx2_upper &&
        kx3_lower < kx3_upper))
    throw std::invalid_argument("simplified fit: expected lower < upper for every bound");
  if (!(c_lower > 1.0 && c_upper < 2.0))
    throw std::invalid_argument("simplified fit: expected bounds of C inside (1, 2)");
  if (!(e_upper <= 1.0)) throw std::invalid_argument("simplified fit: expected E <= 1");
  if (max_iterations < 1) throw std::invalid_argument("simplified fit: max_iterations < 1");
}

namespace {

/// Points with |F_x0| >= 25 % of the peak needed per slip sign to fit that sign's E.
constexpr int kMinCurvedPoints = 10;

using Derivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
using Ad = Eigen::AutoDiffScalar<Derivatives>;

/// SimplifiedMf's coefficient fields as AD scalars (simplifiedMfForce reads them by name).
struct AdSimplified {
  Ad c, e_drive, e_brake, kx1, kx2, kx3;
  double fz0 = 4000.0, lkx = 1.0;
  SlipStiffnessLaw stiffness_law = SlipStiffnessLaw::kFull;
};

double& field(SimplifiedMf& s, SimplifiedParameter p) {
  switch (p) {
    case SimplifiedParameter::kC:
      return s.c;
    case SimplifiedParameter::kEDrive:
      return s.e_drive;
    case SimplifiedParameter::kEBrake:
      return s.e_brake;
    case SimplifiedParameter::kKx1:
      return s.kx1;
    case SimplifiedParameter::kKx2:
      return s.kx2;
    case SimplifiedParameter::kKx3:
    default:
      return s.kx3;
  }
}

Ad& field(AdSimplified& s, SimplifiedParameter p) {
  switch (p) {
    case SimplifiedParameter::kC:
      return s.c;
    case SimplifiedParameter::kEDrive:
      return s.e_drive;
    case SimplifiedParameter::kEBrake:
      return s.e_brake;
    case SimplifiedParameter::kKx1:
      return s.kx1;
    case SimplifiedParameter::kKx2:
      return s.kx2;
    case SimplifiedParameter::kKx3:
    default:
      return s.kx3;
  }
}

}  // namespace

SimplifiedResiduals::SimplifiedResiduals(const SimplifiedMf& start,
                                         std::vector<SimplifiedTarget> targets,
                                         std::vector<SimplifiedParameter> parameters)
    : start_(start), targets_(std::move(targets)), ids_(std::move(parameters)) {}

SimplifiedMf SimplifiedResiduals::at(const Eigen::VectorXd& x) const {
  SimplifiedMf s = start_;
  for (std::size_t j = 0; j < ids_.size(); ++j) field(s, ids_[j]) = x(j);
  return s;
}

void SimplifiedResiduals::evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& r,
                                   Eigen::MatrixXd* jacobian) const {
  const std::size_t m = targets_.size();
  r.resize(static_cast<Eigen::Index>(m));
  if (!jacobian) {
    const SimplifiedMf s = at(x);
    for (std::size_t i = 0; i < m; ++i) {
      const SimplifiedTarget& t = targets_[i];
      r(i) = (s.fx(t.fz, t.kappa, t.mu_max) - t.fx_full) / t.fz;
    }
    return;
  }
  const int n = parameterCount();
  const Derivatives zero = Derivatives::Zero(n);
  AdSimplified a;
  a.c = Ad(start_.c, zero);
  a.e_drive = Ad(start_.e_drive, zero);
  a.e_brake = Ad(start_.e_brake, zero);
  a.kx1 = Ad(start_.kx1, zero);
  a.kx2 = Ad(start_.kx2, zero);
  a.kx3 = Ad(start_.kx3, zero);
  a.fz0 = start_.fz0;
  a.lkx = start_.lkx;
  a.stiffness_law = start_.stiffness_law;
  for (int j = 0; j < n; ++j) field(a, ids_[j]) = Ad(x(j), n, j);
  jacobian->resize(static_cast<Eigen::Index>(m), n);
  for (std::size_t i = 0; i < m; ++i) {
    const SimplifiedTarget& t = targets_[i];
    const Ad f = simplifiedMfForce(a, Ad(t.fz, zero), Ad(t.kappa, zero), Ad(t.mu_max, zero));
    r(i) = (f.value() - t.fx_full) / t.fz;
    jacobian->row(static_cast<Eigen::Index>(i)) = f.derivatives().transpose() / t.fz;
  }
}

std::vector<SimplifiedTarget> simplifiedTargets(const std::vector<SimplifiedFitSet>& sets) {
  std::vector<SimplifiedTarget> targets;
  for (const SimplifiedFitSet& set : sets) {
    MfTyre tyre = set.tyre;
    for (std::size_t i = 0; i < set.points.size(); ++i) {
      const VisitedPoint& p = set.points[i];
      if (!(p.fz > 0) || !std::isfinite(p.kappa) || !std::isfinite(p.lambda_mux))
        throw InputError(set.name, static_cast<int>(i + 1), "Fz",
                         "expected a finite point with F_z > 0");
      tyre.lmux = p.lambda_mux;
      const double full = pureLongitudinalForce<double>(tyre, p.fz, p.kappa, 0.0, 10.0).fx;
      targets.push_back({p.fz, p.kappa, p.lambda_mux * set.mu_reference, full});
    }
  }
  return targets;
}

SimplifiedFitResult fitSimplifiedMf(const SimplifiedMf& start,
                                    const std::vector<SimplifiedFitSet>& sets,
                                    const SimplifiedFitOptions& options) {
  options.validate();
  const std::vector<SimplifiedTarget> targets = simplifiedTargets(sets);
  if (targets.empty()) throw InputError("simplified fit", 0, "", "no visited points");
  // E of one slip sign only shapes the curve away from the linear part: without points there
  // (e.g. the front wheel never drives) it is not identifiable and keeps the start value.
  int drive_points = 0, brake_points = 0;
  for (const SimplifiedTarget& t : targets) {
    if (std::abs(t.fx_full) < 0.25 * t.mu_max * t.fz) continue;
    (t.kappa >= 0 ? drive_points : brake_points)++;
  }
  std::vector<SimplifiedParameter> ids;
  SimplifiedFitResult out;
  for (SimplifiedParameter p : options.parameters) {
    if ((p == SimplifiedParameter::kEDrive && drive_points < kMinCurvedPoints) ||
        (p == SimplifiedParameter::kEBrake && brake_points < kMinCurvedPoints)) {
      out.kept.push_back(p);
      continue;
    }
    const bool used =
        !((p == SimplifiedParameter::kKx2 || p == SimplifiedParameter::kKx3) &&
          start.stiffness_law == SlipStiffnessLaw::kProportional) &&
        !(p == SimplifiedParameter::kKx3 && start.stiffness_law == SlipStiffnessLaw::kLinear);
    if (used) ids.push_back(p);
  }
  const int n = static_cast<int>(ids.size());
  Eigen::VectorXd lower(n), upper(n), x0(n);
  SimplifiedMf s0 = start;
  for (int j = 0; j < n; ++j) {
    switch (ids[j]) {
      case SimplifiedParameter::kC:
        lower(j) = options.c_lower, upper(j) = options.c_upper;
        break;
      case SimplifiedParameter::kEDrive:
      case SimplifiedParameter::kEBrake:
        lower(j) = options.e_lower, upper(j) = options.e_upper;
        break;
      case SimplifiedParameter::kKx1:
        lower(j) = options.kx1_lower, upper(j) = options.kx1_upper;
        break;
      case SimplifiedParameter::kKx2:
        lower(j) = options.kx2_lower, upper(j) = options.kx2_upper;
        break;
      case SimplifiedParameter::kKx3:
        lower(j) = options.kx3_lower, upper(j) = options.kx3_upper;
        break;
    }
    x0(j) = std::clamp(field(s0, ids[j]), lower(j), upper(j));
  }
  const SimplifiedResiduals problem(start, targets, ids);
  Eigen::VectorXd r;
  out.points = static_cast<int>(targets.size());
  // "before" is the start itself (not clamped).
  {
    double sse = 0.0, mx = 0.0;
    for (const SimplifiedTarget& t : targets) {
      const double e = std::abs(start.fx(t.fz, t.kappa, t.mu_max) - t.fx_full) / t.fz;
      sse += e * e;
      mx = std::max(mx, e);
    }
    out.rms_before = std::sqrt(sse / targets.size());
    out.max_before = mx;
  }
  LocalSolveOptions lo;
  lo.max_iterations = options.max_iterations;
  const SolveResult sol = solveLocal(problem, x0, lower, upper, lo);
  out.fitted = problem.at(sol.x);
  out.fitted.e_limited = false;
  out.iterations = sol.iterations;
  out.status = sol.status;
  problem.evaluate(sol.x, r, nullptr);
  out.rms_after = std::sqrt(r.squaredNorm() / r.size());
  out.max_after = r.cwiseAbs().maxCoeff();
  return out;
}

std::vector<VisitedPoint> visitedPoints(const std::vector<TruthSample>& truth, int wheel,
                                        int stride, double min_speed) {
  if (wheel != 1 && wheel != 2) throw std::invalid_argument("visitedPoints: wheel must be 1 or 2");
  if (stride < 1) throw std::invalid_argument("visitedPoints: stride must be >= 1");
  std::vector<VisitedPoint> out;
  for (std::size_t i = 0; i < truth.size(); i += static_cast<std::size_t>(stride)) {
    const TruthSample& t = truth[i];
    if (t.vx < min_speed) continue;
    VisitedPoint p;
    p.fz = wheel == 1 ? t.fz1 : t.fz2;
    p.kappa = wheel == 1 ? t.kappa1 : t.kappa2;
    p.lambda_mux = t.lambda_mux;
    if (p.fz > 0 && std::isfinite(p.kappa)) out.push_back(p);
  }
  return out;
}

}  // namespace motomu::identification

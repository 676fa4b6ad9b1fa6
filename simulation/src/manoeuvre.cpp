/// @file manoeuvre.cpp
/// Manoeuvre options, the torque table and the controllers (sawtooth with shooting, braking,
/// constant speed, coast-down, torque CSV). Design and measured accuracy: docs/plant.md.
#include "motomu/simulation/manoeuvre.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "motomu/core/config.hpp"
#include "motomu/core/csv_reader.hpp"

namespace motomu {

const char* toString(ManoeuvreType type) {
  switch (type) {
    case ManoeuvreType::kSawtooth:
      return "sawtooth";
    case ManoeuvreType::kConstantSpeed:
      return "constant_speed";
    case ManoeuvreType::kCoastDown:
      return "coast_down";
    case ManoeuvreType::kBraking:
      return "braking";
    case ManoeuvreType::kTorqueCsv:
      return "torque_csv";
  }
  return "?";
}

const char* toString(SegmentKind kind) { return kind == SegmentKind::kDrive ? "drive" : "brake"; }

namespace {
void check(bool ok, const std::string& field, const std::string& expectation, double value) {
  if (!ok) {
    std::ostringstream msg;
    msg << "manoeuvre." << field << ": expected " << expectation << ", got " << value;
    throw std::invalid_argument(msg.str());
  }
}
bool in(double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; }

// Ranges shared by validate() and fromConfig().
constexpr double kMinExcitation = 0.01, kMaxExcitation = 1.0;
}  // namespace

void SawtoothOptions::validate() const {
  check(in(segment, 0.01, 600), "segment", "0.01 <= segment <= 600 s", segment);
  check(in(wheelie_margin, 0.1, 1.0), "wheelie_margin", "0.1 <= margin <= 1", wheelie_margin);
  check(in(drag_factor, 0, 20), "drag_factor", "0 <= factor <= 20", drag_factor);
  check(in(speed_gain, 0, 20), "speed_gain", "0 <= gain <= 20 1/s", speed_gain);
  check(in(max_compensation, 0, 1), "max_compensation", "0 <= fraction <= 1", max_compensation);
  check(in(tolerance, 1e-6, 0.1), "tolerance", "1e-6 <= tolerance <= 0.1", tolerance);
  check(max_iterations >= 1 && max_iterations <= 50, "max_iterations", "1..50", max_iterations);
  check(in(start_delay, 0, 1e5), "start_delay", "0 <= start_delay <= 1e5 s", start_delay);
}

void BrakingOptions::validate() const {
  check(in(start, 0, 1e5), "start", "0 <= start <= 1e5 s", start);
  check(in(ramp, 0, 1e4), "ramp", "0 <= ramp <= 1e4 s", ramp);
  check(in(torque, 0, 1e5), "torque", "0 <= torque <= 1e5 N m", torque);
  check(torque > 0 || ramp >= 0.01, "ramp", "ramp >= 0.01 s when ramping to an excitation", ramp);
}

void ConstantSpeedOptions::validate() const {
  check(speed < 0 || in(speed, 0, 150), "speed", "0 <= speed <= 150 m/s (or < 0: initial)", speed);
  check(in(gain, 0, 100), "gain", "0 <= gain <= 100 1/s", gain);
}

bool ManoeuvreOptions::usesExcitation() const {
  return type == ManoeuvreType::kSawtooth ||
         (type == ManoeuvreType::kBraking && braking.torque == 0.0);
}

bool ManoeuvreOptions::isOpenLoop() const {
  return type == ManoeuvreType::kCoastDown || type == ManoeuvreType::kTorqueCsv ||
         (type == ManoeuvreType::kBraking && braking.torque > 0.0);
}

void ManoeuvreOptions::validate() const {
  if (usesExcitation()) {
    check(in(excitation, kMinExcitation, kMaxExcitation), "excitation", "0.01 <= e <= 1",
          excitation);
  }
  switch (type) {
    case ManoeuvreType::kSawtooth:
      sawtooth.validate();
      break;
    case ManoeuvreType::kBraking:
      braking.validate();
      break;
    case ManoeuvreType::kConstantSpeed:
      constant_speed.validate();
      break;
    case ManoeuvreType::kTorqueCsv:
      if (torque_table.empty()) {
        throw std::invalid_argument("manoeuvre.file: torque_csv needs a torque table");
      }
      break;
    case ManoeuvreType::kCoastDown:
      break;
  }
}

ManoeuvreOptions ManoeuvreOptions::fromConfig(const ConfigMap& map) {
  ManoeuvreOptions o;
  const std::string type = map.choice(
      "type", "sawtooth", {"sawtooth", "constant_speed", "coast_down", "braking", "torque_csv"});
  if (type == "sawtooth") {
    o.type = ManoeuvreType::kSawtooth;
    SawtoothOptions& s = o.sawtooth;
    o.excitation = map.number("excitation", o.excitation, kMinExcitation, kMaxExcitation);
    s.segment = map.number("segment", s.segment, 0.01, 600);
    s.wheelie_margin = map.number("wheelie_margin", s.wheelie_margin, 0.1, 1.0);
    s.drag_compensation = map.boolean("drag_compensation", s.drag_compensation);
    s.drag_factor = map.number("drag_factor", s.drag_factor, 0, 20);
    s.speed_gain = map.number("speed_gain", s.speed_gain, 0, 20);
    s.max_compensation = map.number("max_compensation", s.max_compensation, 0, 1);
    s.tolerance = map.number("tolerance", s.tolerance, 1e-6, 0.1);
    s.max_iterations = map.integer("max_iterations", s.max_iterations, 1, 50);
    s.start_delay = map.number("start_delay", s.start_delay, 0, 1e5);
    s.ramp_friction = map.choice("ramp_friction", "end", {"end", "lowest"}) == "lowest"
                          ? RampFriction::kLowest
                          : RampFriction::kEnd;
  } else if (type == "braking") {
    o.type = ManoeuvreType::kBraking;
    BrakingOptions& b = o.braking;
    b.start = map.number("start", b.start, 0, 1e5);
    b.ramp = map.number("ramp", b.ramp, 0, 1e4);
    b.torque = map.number("torque", b.torque, 0, 1e5);
    if (map.has("torque") && map.has("excitation")) {
      map.fail("excitation", "give either torque or excitation for braking, not both");
    }
    if (map.has("torque") && b.torque == 0) map.fail("torque", "expected a brake torque > 0 N m");
    o.excitation = map.number("excitation", o.excitation, kMinExcitation, kMaxExcitation);
    if (b.torque == 0 && b.ramp < 0.01) {
      map.fail("ramp", "expected ramp >= 0.01 s when ramping to an excitation");
    }
  } else if (type == "constant_speed") {
    o.type = ManoeuvreType::kConstantSpeed;
    o.constant_speed.speed = map.number("speed", -1.0, 0, 150);
    o.constant_speed.gain = map.number("gain", o.constant_speed.gain, 0, 100);
  } else if (type == "coast_down") {
    o.type = ManoeuvreType::kCoastDown;
  } else {
    o.type = ManoeuvreType::kTorqueCsv;
    if (!map.has("file")) map.fail("file", "torque_csv needs a file (CSV with t,T1,T2)");
    o.torque_file = map.path("file");
    o.torque_table = TorqueTable::fromCsvFile(o.torque_file);
  }
  map.finish();
  try {
    o.validate();
  } catch (const std::invalid_argument& e) {
    map.fail("", e.what());
  }
  return o;
}

// ---------------------------------------------------------------------------------------------
// Torque table.

TorqueTable TorqueTable::fromCsvFile(const std::string& path) {
  const detail::CsvTable csv = detail::readCsv(path, /*allow_nan=*/false);
  const int ct = csv.column("t"), c1 = csv.column("T1"), c2 = csv.column("T2");
  for (const auto& name : csv.columns) {
    if (name != "t" && name != "T1" && name != "T2") {
      throw InputError(path, csv.header_line, name,
                       "unknown column (a torque file has exactly the columns t,T1,T2)");
    }
  }
  if (ct < 0 || c1 < 0 || c2 < 0) {
    const std::string missing = ct < 0 ? "t" : (c1 < 0 ? "T1" : "T2");
    throw InputError(path, csv.header_line, missing,
                     "missing column (a torque file has exactly the columns t,T1,T2)");
  }
  if (csv.rows.empty()) throw InputError(path, csv.header_line, "", "no data rows");
  TorqueTable table;
  table.source_ = path;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    const double t = csv.rows[i][ct];
    if (!table.t_.empty() && !(t > table.t_.back())) {
      std::ostringstream msg;
      msg << "column " << (ct + 1) << ": t must increase strictly, got " << t << " after "
          << table.t_.back();
      throw InputError(path, csv.lines[i], "t", msg.str());
    }
    for (const int c : {c1, c2}) {
      if (std::abs(csv.rows[i][c]) > 1e5) {
        std::ostringstream msg;
        msg << "column " << (c + 1) << ": |torque| must be <= 1e5 N m, got " << csv.rows[i][c];
        throw InputError(path, csv.lines[i], csv.columns[c], msg.str());
      }
    }
    table.t_.push_back(t);
    table.t1_.push_back(csv.rows[i][c1]);
    table.t2_.push_back(csv.rows[i][c2]);
  }
  return table;
}

void TorqueTable::at(double t, double* torque_front, double* torque_rear) const {
  if (t_.empty()) throw std::invalid_argument("torque table is empty");
  if (t <= t_.front()) {
    *torque_front = t1_.front();
    *torque_rear = t2_.front();
    return;
  }
  if (t >= t_.back()) {
    *torque_front = t1_.back();
    *torque_rear = t2_.back();
    return;
  }
  // Monotone time in simulations: start from the last interval.
  if (cursor_ >= t_.size() - 1 || t_[cursor_] > t) cursor_ = 0;
  while (t_[cursor_ + 1] < t) ++cursor_;
  const std::size_t i = cursor_;
  const double w = (t - t_[i]) / (t_[i + 1] - t_[i]);
  *torque_front = t1_[i] + w * (t1_[i + 1] - t1_[i]);
  *torque_rear = t2_[i] + w * (t2_[i + 1] - t2_[i]);
}

// ---------------------------------------------------------------------------------------------
// Controllers.

namespace {

/// What a simulated ramp reached at its last sample.
struct RampEnd {
  bool lifted = false;     ///< wheelie/stoppie on the way
  double mu = 0.0;         ///< mu_i of the excited wheel (signed)
  double tyre_mu_max = 0;  ///< lambda mu_peak,i(F_zi) at the end
  double mu_other = 0.0;   ///< mu of the other wheel
  double mu_max = 0.0;     ///< plant.muMax() at the end
  bool past_peak = false;  ///< dF_xi/dkappa_i < 0 at the end: the tyre is beyond its peak
};

/// A ramp law: torques at sample j of the ramp for a peak P and the current speed.
using RampLaw = std::function<TorqueCommand(std::int64_t j, double peak, double vx)>;

/// Simulates samples 0..n-1 of a ramp on a copy of the plant and evaluates the last one. A
/// lift-off at the end of the ramp (or on the way, if the plant stops on lift-off) means the
/// peak was too high.
RampEnd simulateRamp(Plant plant, const RampLaw& law, std::int64_t n, double peak, int wheel) {
  RampEnd out;
  const bool stop = plant.options().stop_on_lift_off;
  for (std::int64_t j = 0; j < n; ++j) {
    const TorqueCommand u = law(j, peak, plant.state()(kVx));
    const PlantEvaluation e = plant.evaluate(u.front, u.rear);
    if ((stop || j == n - 1) && (e.lift_off_front() || e.lift_off_rear())) {
      out.lifted = true;
      return out;
    }
    if (j == n - 1) {
      const double mu1 = tractionCoefficient(e.forces.fx1, e.fz1);
      const double mu2 = tractionCoefficient(e.forces.fx2, e.fz2);
      out.mu = wheel == 1 ? mu1 : mu2;
      out.mu_other = wheel == 1 ? mu2 : mu1;
      out.tyre_mu_max = plant.tyrePeakFriction(wheel, wheel == 1 ? e.fz1 : e.fz2);
      out.mu_max = plant.muMax();
      // Slope of the tyre curve at the end-of-ramp slip (central difference).
      const MfTyre& tyre = wheel == 1 ? plant.frontTyre() : plant.rearTyre();
      const double fz = wheel == 1 ? e.fz1 : e.fz2;
      const double kappa = wheel == 1 ? e.forces.kappa1 : e.forces.kappa2;
      const double vx = plant.state()(kVx), dk = 1e-6;
      const double slope = pureLongitudinalForce<double>(tyre, fz, kappa + dk, 0.0, vx).fx -
                           pureLongitudinalForce<double>(tyre, fz, kappa - dk, 0.0, vx).fx;
      out.past_peak = fz > 0.0 && slope < 0.0;
      return out;
    }
    const StepOutcome s = plant.advance(u.front, u.rear, &e);
    if (stop && (s.wheelie || s.stoppie)) {
      out.lifted = true;
      return out;
    }
  }
  return out;
}

struct ShootResult {
  double peak = 0.0;
  int iterations = 0;
  bool converged = false;
};

/// The planned part of a segment's record (the outcome is filled in when the ramp ends).
SegmentResult plannedSegment(SegmentKind kind, int wheel, double t_start, double t_end,
                             double requested, double limit_mu, const ShootResult& shot,
                             double v_start) {
  SegmentResult rec;
  rec.kind = kind;
  rec.wheel = wheel;
  rec.t_start = t_start;
  rec.t_end = t_end;
  rec.requested = requested;
  rec.limit_mu = limit_mu;
  rec.peak_torque = shot.peak;
  rec.iterations = shot.iterations;
  rec.converged = shot.converged;
  rec.v_start = v_start;
  return rec;
}

/// Chooses the ramp peak P >= 0 so that |mu_i(end)| = min(e mu_peak,i(end), cap) to `tol`.
/// f(P) = |mu_i(end)| / target(end) - 1 (each f is one simulated ramp on a plant copy) rises
/// with P up to the tyre's peak and falls beyond it (the wheel spins up or locks), so the
/// search keeps a bracket [lo, hi] on the rising branch: lo = the largest P with f < 0 below
/// the peak, hi = the smallest P with f > 0, past the peak (dF_x/dkappa < 0 at the end of the
/// ramp, or more torque and less mu than a smaller P) or lifting a wheel. Steps: P0 = the
/// quasi-static guess, then secant (or P / (1 + f) with one point), regula falsi inside a bracket,
/// bisection when a step leaves it.
ShootResult shootPeak(const Plant& plant, const RampLaw& law, std::int64_t n, int wheel, double e,
                      double cap, double p0, double tol, int max_iterations) {
  struct Point {
    double p, f;
  };
  std::vector<Point> rising;  // points with f < 0 on the rising branch, by evaluation order
  double lo = 0.0, f_lo = -1.0, hi = std::numeric_limits<double>::infinity(), f_hi = 0.0;
  bool hi_rising = false;  // hi is a point with f > 0 (not a past-peak or lifted one)
  std::vector<Point> all;
  ShootResult best;
  double best_f = std::numeric_limits<double>::infinity();
  double p = std::max(p0, 0.0);
  for (int it = 0; it < max_iterations; ++it) {
    const RampEnd r = simulateRamp(plant, law, n, p, wheel);
    ++best.iterations;
    if (r.lifted) {
      if (p < hi) {
        hi = p;
        hi_rising = false;
      }
    } else {
      const double target = std::min(e * r.tyre_mu_max, cap);
      const double f = std::abs(r.mu) / target - 1.0;
      if (std::abs(f) < best_f) {
        best_f = std::abs(f);
        best.peak = p;
      }
      if (std::abs(f) <= tol) {
        best.converged = true;
        break;
      }
      bool past_peak = r.past_peak;
      for (const Point& q : all) {
        if (q.p < p && q.f > f) past_peak = true;  // more torque, less mu: beyond the peak
        if (q.p > p && q.f < f && q.p < hi) {      // q was beyond the peak
          hi = q.p;
          hi_rising = false;
        }
      }
      all.push_back({p, f});
      if (f > 0.0 || past_peak) {
        if (p < hi) {
          hi = p;
          hi_rising = !past_peak;
          f_hi = f;
        }
      } else if (p >= lo && p < hi) {
        lo = p;
        f_lo = f;
        rising.push_back({p, f});
      }
    }
    double next;
    if (hi_rising && !rising.empty()) {
      next = lo - f_lo * (hi - lo) / (f_hi - f_lo);  // regula falsi
    } else if (rising.size() >= 2) {
      const Point& a = rising[rising.size() - 2];
      const Point& b = rising.back();
      next = b.f != a.f ? b.p - b.f * (b.p - a.p) / (b.f - a.f) : b.p / (1.0 + b.f);
    } else if (!rising.empty()) {
      next = lo / (1.0 + f_lo);  // |mu| roughly proportional to P
    } else {
      next = std::isfinite(hi) ? 0.5 * hi : 2.0 * p + 1.0;
    }
    if (!std::isfinite(next)) next = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * lo + 1.0;
    if (std::isfinite(hi) && (next <= lo || next >= hi)) next = 0.5 * (lo + hi);
    if (!std::isfinite(hi) && next <= lo) next = 1.5 * lo + 1.0;
    p = std::max(next, 0.0);
  }
  return best;
}

double effectiveMass(const BikeParameters& b) {
  return b.mass + b.inertia_front / (b.radius_front * b.radius_front) +
         b.inertia_rear / (b.radius_rear * b.radius_rear);
}

/// Quasi-static end-of-ramp torque magnitude for a target |mu| on `wheel` (speed v):
/// drive: F_z2 = (m g a - F_roll h)/(p - mu h), F_x2 = mu F_z2,
///        a_x = (F_x2 - F_res)/(m + I_1/r_1^2), T_2 = r_2 F_x2 + I_2 a_x / r_2;
/// brake: F_z1 = (m g b + F_roll h)/(p - mu h), F_x1 = -mu F_z1,
///        a_x = (F_x1 - F_res)/(m + I_2/r_2^2), T_1 = r_1 F_x1 + I_1 a_x / r_1.
/// The target mu = min(e lambda_end mu_peak,i(F_zi), cap) is iterated with the load.
struct QuasiStatic {
  double torque = 0.0;  ///< |T_i| at the end of the ramp, N m
  double force = 0.0;   ///< |F_xi| at the end of the ramp, N
};

QuasiStatic quasiStaticEnd(const Plant& plant, int wheel, double e, double cap, double lambda_end,
                           double v) {
  const BikeParameters& b = plant.bike();
  const double mg = b.mass * b.gravity, p = b.wheelbase, h = b.cg_height;
  const double roll = b.rolling_resistance * mg;
  const double scale = lambda_end / plant.lambda();
  const double res = resistiveForce(b, v);
  double mu = 0.0, fz = 0.0;
  const WheelLoads<double> w0 = plant.staticLoads();
  double fz_guess = wheel == 1 ? w0.front : w0.rear;
  for (int i = 0; i < 4; ++i) {
    mu = std::min(e * scale * plant.tyrePeakFriction(wheel, fz_guess), cap);
    fz = wheel == 1 ? (mg * b.cg_to_rear + roll * h) / (p - mu * h)
                    : (mg * b.cgToFront() - roll * h) / (p - mu * h);
    fz_guess = fz;
  }
  QuasiStatic q;
  q.force = mu * fz;
  if (wheel == 2) {
    const double fx = mu * fz;
    const double ax = (fx - res) / (b.mass + b.inertia_front / (b.radius_front * b.radius_front));
    q.torque = b.radius_rear * fx + b.inertia_rear * ax / b.radius_rear;
  } else {
    const double fx = -mu * fz;
    const double ax = (fx - res) / (b.mass + b.inertia_rear / (b.radius_rear * b.radius_rear));
    q.torque = -(b.radius_front * fx + b.inertia_front * ax / b.radius_front);
  }
  return q;
}

/// Wheelie limit mu_2 = b/h (F_z1 = 0) and stoppie limit mu_1 = a/h (F_z2 = 0).
double liftLimit(const BikeParameters& b, int wheel) {
  return wheel == 2 ? b.cg_to_rear / b.cg_height : b.cgToFront() / b.cg_height;
}

/// Fills the end-of-ramp fields of a segment record from the main run's evaluation.
void recordEnd(const Plant& plant, const PlantEvaluation& e, double cap, SegmentResult* rec) {
  const double mu1 = tractionCoefficient(e.forces.fx1, e.fz1);
  const double mu2 = tractionCoefficient(e.forces.fx2, e.fz2);
  rec->achieved_mu = rec->wheel == 1 ? mu1 : mu2;
  rec->tyre_mu_max = plant.tyrePeakFriction(rec->wheel, rec->wheel == 1 ? e.fz1 : e.fz2);
  const double uncapped = rec->requested * rec->friction_ratio * rec->tyre_mu_max;
  rec->capped = uncapped > cap;
  rec->target_mu = std::min(uncapped, cap);
  rec->excitation = std::abs(rec->achieved_mu) / rec->tyre_mu_max;
  rec->excitation_log = std::max(std::abs(mu1), std::abs(mu2)) / plant.muMax();
  rec->complete = true;
  rec->v_end = plant.state()(kVx);
}

class SawtoothController : public ManoeuvreController {
 public:
  SawtoothController(const SawtoothOptions& options, double excitation, double v_ref,
                     double end_time)
      : o_(options), e_(excitation), v_ref_(v_ref), end_time_(end_time) {}

  TorqueCommand command(const Plant& plant) override {
    if (n_ == 0) {
      n_ = std::max<std::int64_t>(2, std::llround(o_.segment / plant.step()));
      k0_ = std::llround(o_.start_delay / plant.step());
    }
    const std::int64_t k = plant.stepIndex() - k0_;
    if (k < 0) return leadIn(plant);
    const std::int64_t seg = k / n_;
    if (seg != planned_) {
      // No segment starts at or after the end of the run.
      if (plant.time() >= end_time_ - 0.5 * plant.step()) return {};
      plan(plant, seg);
    }
    return law(k - seg * n_, peak_, plant.state()(kVx), plant.bike());
  }

  void observe(const Plant& plant, const TorqueCommand&, const PlantEvaluation& e) override {
    const std::int64_t k = plant.stepIndex() - k0_;
    if (n_ == 0 || k < 0 || records_.empty() || k / n_ != planned_ || k % n_ != n_ - 1) return;
    SegmentResult& rec = records_.back();
    recordEnd(plant, e, o_.wheelie_margin * rec.limit_mu, &rec);
  }

  std::vector<SegmentResult> segments() const override { return records_; }

 private:
  /// The lead-in before the first ramp: T_2 = r_2 max(0, F_res(v) + m_eff k_v (v_ref - v))
  /// with drag compensation, no torque without.
  TorqueCommand leadIn(const Plant& plant) const {
    TorqueCommand u;
    if (!o_.drag_compensation) return u;
    const BikeParameters& b = plant.bike();
    const double v = plant.state()(kVx);
    u.rear = b.radius_rear *
             std::max(0.0, resistiveForce(b, v) + effectiveMass(b) * o_.speed_gain * (v_ref_ - v));
    return u;
  }

  /// lambda_mux a ramp over [t_start, t_end] aims at: the value at its end, or with
  /// RampFriction::kLowest the lowest value the plant applies at any of its samples.
  double aimedFriction(const Plant& plant, double t_end, double lambda_end) const {
    if (o_.ramp_friction != RampFriction::kLowest) return lambda_end;
    const double eps = 1e-9 * plant.step();
    double lowest = std::min(lambda_end, plant.friction().at(plant.time() + eps));
    for (const FrictionStep& f : plant.friction().steps()) {
      if (f.t > plant.time() + eps && f.t <= t_end + eps) lowest = std::min(lowest, f.lambda_mux);
    }
    return lowest;
  }

  TorqueCommand law(std::int64_t j, double peak, double vx, const BikeParameters& b) const {
    TorqueCommand u;
    const double ramp = peak * static_cast<double>(j) / static_cast<double>(n_ - 1);
    if (kind_ == SegmentKind::kDrive) {
      double comp = 0.0;
      if (o_.drag_compensation) {
        // T_comp = r_2 min(c_max F_target, max(0, c F_res(v) + m k_v (v_ref - v_start)))
        const double force =
            o_.drag_factor * resistiveForce(b, vx) + b.mass * o_.speed_gain * (v_ref_ - v_start_);
        comp = b.radius_rear * std::min(comp_limit_, std::max(0.0, force));
      }
      u.rear = ramp + comp;
    } else {
      u.front = -ramp;
    }
    return u;
  }

  void plan(const Plant& plant, std::int64_t seg) {
    planned_ = seg;
    kind_ = seg % 2 == 0 ? SegmentKind::kDrive : SegmentKind::kBrake;
    const int kind = kind_ == SegmentKind::kDrive ? 0 : 1;
    v_start_ = plant.state()(kVx);
    const int wheel = kind_ == SegmentKind::kDrive ? 2 : 1;
    const double limit = liftLimit(plant.bike(), wheel);
    const double cap = o_.wheelie_margin * limit;
    const double t_end = plant.time() + static_cast<double>(n_ - 1) * plant.step();
    const double lambda_end = plant.friction().at(t_end + 1e-9 * plant.step());
    // The end-of-ramp target is e * ratio * mu_peak(end): ratio = 1 unless the ramp aims at a
    // lower friction than its end's.
    const double ratio = aimedFriction(plant, t_end, lambda_end) / lambda_end;
    const double e_aim = e_ * ratio;
    const BikeParameters& b = plant.bike();
    // Quasi-static guess of the end-of-ramp torque, minus the drag compensation there.
    const QuasiStatic q = quasiStaticEnd(plant, wheel, e_aim, cap, lambda_end, v_start_);
    comp_limit_ = o_.max_compensation * q.force;
    double p_qs = q.torque;
    if (kind_ == SegmentKind::kDrive) p_qs -= law(n_ - 1, 0.0, v_start_, b).rear;
    p_qs = std::max(p_qs, 0.0);
    // Warm start: the correction of the quasi-static guess found by the last segment of the
    // same kind at the same lambda_mux (the manoeuvre repeats itself on each friction level).
    const auto key = std::make_pair(kind, lambda_end);
    const auto known = correction_.find(key);
    const double p0 = p_qs * (known != correction_.end() ? known->second : last_correction_[kind]);
    const RampLaw ramp_law = [this, &b](std::int64_t j, double peak, double vx) {
      return law(j, peak, vx, b);
    };
    const ShootResult s =
        shootPeak(plant, ramp_law, n_, wheel, e_aim, cap, p0, o_.tolerance, o_.max_iterations);
    peak_ = s.peak;
    // A ramp across a step (ratio < 1) does not teach the correction of its friction level.
    if (s.converged && p_qs > 0 && s.peak > 0 && ratio == 1.0) {
      correction_[key] = last_correction_[kind] = s.peak / p_qs;
    }
    SegmentResult rec = plannedSegment(kind_, wheel, plant.time(), t_end, e_, limit, s, v_start_);
    rec.friction_ratio = ratio;
    rec.index = static_cast<int>(seg);
    records_.push_back(rec);
  }

  SawtoothOptions o_;
  double e_;
  double v_ref_;
  double end_time_;
  std::int64_t n_ = 0;   ///< samples per segment
  std::int64_t k0_ = 0;  ///< plant step of the first ramp (start_delay)
  std::int64_t planned_ = -1;
  SegmentKind kind_ = SegmentKind::kDrive;
  double peak_ = 0.0;
  double v_start_ = 0.0;
  double comp_limit_ = 0.0;  ///< N, limit of the compensation force
  /// Converged peak / quasi-static peak, per (kind, lambda_mux) and the last one per kind.
  std::map<std::pair<int, double>, double> correction_;
  double last_correction_[2] = {1.0, 1.0};
  std::vector<SegmentResult> records_;
};

class BrakingController : public ManoeuvreController {
 public:
  BrakingController(const BrakingOptions& options, double excitation)
      : o_(options), e_(excitation) {}

  TorqueCommand command(const Plant& plant) override {
    if (n_ == 0) {
      k_start_ = std::llround(o_.start / plant.step());
      n_ = std::max<std::int64_t>(2, std::llround(o_.ramp / plant.step()));
      if (o_.torque > 0) {
        peak_ = o_.torque;
        if (o_.ramp == 0) n_ = 1;
      }
    }
    const std::int64_t j = plant.stepIndex() - k_start_;
    if (j == 0 && o_.torque == 0) plan(plant);
    return law(j, peak_);
  }

  void observe(const Plant& plant, const TorqueCommand&, const PlantEvaluation& e) override {
    if (records_.empty() || plant.stepIndex() - k_start_ != n_ - 1) return;
    SegmentResult& rec = records_.back();
    recordEnd(plant, e, o_margin_ * rec.limit_mu, &rec);
  }

  std::vector<SegmentResult> segments() const override { return records_; }

 private:
  TorqueCommand law(std::int64_t j, double peak) const {
    TorqueCommand u;
    if (j < 0) return u;
    u.front = j >= n_ - 1 ? -peak : -peak * static_cast<double>(j) / static_cast<double>(n_ - 1);
    return u;
  }

  void plan(const Plant& plant) {
    const double limit = liftLimit(plant.bike(), 1);
    const double cap = o_margin_ * limit;
    const double t_end = plant.time() + static_cast<double>(n_ - 1) * plant.step();
    const double lambda_end = plant.friction().at(t_end + 1e-9 * plant.step());
    const double p0 = quasiStaticEnd(plant, 1, e_, cap, lambda_end, plant.state()(kVx)).torque;
    const RampLaw ramp_law = [this](std::int64_t j, double peak, double) { return law(j, peak); };
    const ShootResult s = shootPeak(plant, ramp_law, n_, 1, e_, cap, p0, 1e-3, 8);
    peak_ = s.peak;
    records_.push_back(plannedSegment(SegmentKind::kBrake, 1, plant.time(), t_end, e_, limit, s,
                                      plant.state()(kVx)));
  }

  BrakingOptions o_;
  double e_;
  double o_margin_ = 0.95;  ///< stoppie margin (as the sawtooth default)
  std::int64_t k_start_ = 0, n_ = 0;
  double peak_ = 0.0;
  std::vector<SegmentResult> records_;
};

class ConstantSpeedController : public ManoeuvreController {
 public:
  ConstantSpeedController(const ConstantSpeedOptions& options, double initial_speed)
      : o_(options), v_ref_(options.speed >= 0 ? options.speed : initial_speed) {}
  TorqueCommand command(const Plant& plant) override {
    const BikeParameters& b = plant.bike();
    const double v = plant.state()(kVx);
    // T_2 = r_2 max(0, F_res(v) + m_eff k (v_ref - v))
    TorqueCommand u;
    u.rear = b.radius_rear *
             std::max(0.0, resistiveForce(b, v) + effectiveMass(b) * o_.gain * (v_ref_ - v));
    return u;
  }

 private:
  ConstantSpeedOptions o_;
  double v_ref_;
};

class CoastDownController : public ManoeuvreController {
 public:
  TorqueCommand command(const Plant&) override { return {}; }
};

class TorqueCsvController : public ManoeuvreController {
 public:
  explicit TorqueCsvController(const TorqueTable& table) : table_(table) {}
  TorqueCommand command(const Plant& plant) override {
    TorqueCommand u;
    table_.at(plant.time(), &u.front, &u.rear);
    return u;
  }

 private:
  TorqueTable table_;
};

}  // namespace

std::unique_ptr<ManoeuvreController> makeController(const ManoeuvreOptions& options,
                                                    double initial_speed, double end_time) {
  options.validate();
  switch (options.type) {
    case ManoeuvreType::kSawtooth:
      return std::make_unique<SawtoothController>(options.sawtooth, options.excitation,
                                                  initial_speed, end_time);
    case ManoeuvreType::kBraking:
      return std::make_unique<BrakingController>(options.braking, options.excitation);
    case ManoeuvreType::kConstantSpeed:
      return std::make_unique<ConstantSpeedController>(options.constant_speed, initial_speed);
    case ManoeuvreType::kCoastDown:
      return std::make_unique<CoastDownController>();
    case ManoeuvreType::kTorqueCsv:
      return std::make_unique<TorqueCsvController>(options.torque_table);
  }
  throw std::logic_error("unknown manoeuvre type");
}

}  // namespace motomu

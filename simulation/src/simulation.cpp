/// @file simulation.cpp
/// The simulation loop and its summary.
#include "motomu/simulation/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

namespace motomu {

const char* toString(SimulationEventType type) {
  switch (type) {
    case SimulationEventType::kWheelie:
      return "wheelie";
    case SimulationEventType::kStoppie:
      return "stoppie";
    case SimulationEventType::kWheelLock:
      return "wheel-lock";
  }
  return "?";
}

namespace {
/// Opens an event when `active` becomes true and closes it when it becomes false.
struct EventTracker {
  SimulationEventType type;
  int wheel;
  int open = -1;  ///< index of the ongoing event, -1 if none
  void update(bool active, double t, double vx, std::vector<SimulationEvent>* events) {
    if (active && open < 0) {
      open = static_cast<int>(events->size());
      events->push_back({type, t, wheel, vx, t});
    } else if (!active && open >= 0) {
      (*events)[open].t_end = t;
      open = -1;
    }
  }
  void finish(double t, std::vector<SimulationEvent>* events) {
    if (open >= 0) (*events)[open].t_end = t;
    open = -1;
  }
};

/// The simulation loop. With `sensors` the samples are sensor readings; without, they are the
/// exact signals the sensor model would be given (applied torques, a_x = dv_x/dt, omega_i),
/// which resample() turns into the readings of any seed. Nothing in the loop reads a sample:
/// the manoeuvre sees the plant (truth) only, so the trajectory does not depend on `sensors`.
SimulationResult run(const Scenario& scenario, SensorModel* sensors) {
  scenario.validate();
  Plant plant(scenario.plantBike(), scenario.front_tyre, scenario.rear_tyre, scenario.plant,
              FrictionSchedule(scenario.friction), scenario.road);
  if (!scenario.tyre_schedule.empty()) {
    plant.setTyreSchedule(TyreScalingSchedule(scenario.tyre_schedule));
  }
  plant.reset(scenario.initial_speed);
  const std::unique_ptr<ManoeuvreController> controller =
      makeController(scenario.manoeuvre, scenario.initial_speed, scenario.duration);
  const bool stop_on_lift_off = scenario.plant.stop_on_lift_off;

  SimulationResult r;
  r.decimation = scenario.decimation();
  r.mu_reference = plant.muReference();
  const double h = plant.step();
  const std::int64_t n_steps = std::llround(scenario.duration / h);
  const std::size_t n_samples = static_cast<std::size_t>(n_steps / r.decimation + 1);
  r.log.samples.reserve(n_samples);
  r.log.truth.reserve(n_samples);
  r.v_min = r.v_max = plant.state()(kVx);
  double lambda_prev = plant.lambda();
  EventTracker wheelie{SimulationEventType::kWheelie, 1};
  EventTracker stoppie{SimulationEventType::kStoppie, 2};
  EventTracker lock[2] = {{SimulationEventType::kWheelLock, 1},
                          {SimulationEventType::kWheelLock, 2}};
  bool locked[2] = {false, false};

  for (std::int64_t k = 0;; ++k) {
    const double t = plant.time();
    if (plant.lambda() != lambda_prev) {
      r.friction_steps.push_back(
          {t, lambda_prev, plant.lambda(), lambda_prev * plant.muReference(), plant.muMax()});
      lambda_prev = plant.lambda();
    }
    const TorqueCommand u = controller->command(plant);
    const PlantEvaluation e = plant.evaluate(u.front, u.rear);
    const PlantState<double>& x = plant.state();
    if (stop_on_lift_off && (e.lift_off_front() || e.lift_off_rear())) {
      (e.lift_off_front() ? wheelie : stoppie).update(true, t, x(kVx), &r.events);
      r.stopped_early = true;
      break;
    }
    wheelie.update(e.lift_off_front(), t, x(kVx), &r.events);
    stoppie.update(e.lift_off_rear(), t, x(kVx), &r.events);
    controller->observe(plant, u, e);
    r.v_min = std::min(r.v_min, x(kVx));
    r.v_max = std::max(r.v_max, x(kVx));
    if (k % r.decimation == 0) {
      if (sensors) {
        r.log.samples.push_back(
            sensors->measure(t, u.front, u.rear, e.forces.ax, x(kOmega1), x(kOmega2)));
      } else {
        r.log.samples.push_back({t, u.front, u.rear, e.forces.ax, x(kOmega1), x(kOmega2)});
      }
      TruthSample truth;
      truth.vx = x(kVx);
      truth.omega1 = x(kOmega1);
      truth.omega2 = x(kOmega2);
      truth.mu_max = plant.muMax();
      truth.lambda_mux = plant.lambda();
      truth.kappa1 = e.forces.kappa1;
      truth.kappa2 = e.forces.kappa2;
      truth.fx1 = e.forces.fx1;
      truth.fx2 = e.forces.fx2;
      truth.fz1 = e.fz1;
      truth.fz2 = e.fz2;
      truth.mu1 = tractionCoefficient(e.forces.fx1, e.fz1);
      truth.mu2 = tractionCoefficient(e.forces.fx2, e.fz2);
      r.log.truth.push_back(truth);
      r.t_end = t;
    }
    if (k >= n_steps) break;
    const StepOutcome out = plant.advance(u.front, u.rear, &e);
    ++r.plant_steps;
    r.substeps += out.substeps;
    r.load_evaluations += e.load_iterations + out.load_iterations;
    const double v = plant.state()(kVx);
    if (stop_on_lift_off && (out.wheelie || out.stoppie)) {
      (out.wheelie ? wheelie : stoppie).update(true, plant.time(), v, &r.events);
      r.stopped_early = true;
      break;
    }
    for (int w = 0; w < 2; ++w) {
      // Locked: omega_i held at 0 by the brake. At standstill a wheel is "held", not locked:
      // below lock_speed an ongoing lock neither starts nor ends.
      if (!out.locked[w]) {
        locked[w] = false;
      } else if (v > scenario.plant.lock_speed) {
        locked[w] = true;
      }
      lock[w].update(locked[w], plant.time(), v, &r.events);
    }
  }
  const double t_last = plant.time();
  wheelie.finish(t_last, &r.events);
  stoppie.finish(t_last, &r.events);
  lock[0].finish(t_last, &r.events);
  lock[1].finish(t_last, &r.events);
  r.segments = controller->segments();
  r.noise_free = sensors == nullptr;
  r.truth_key = truthKey(scenario);
  return r;
}

}  // namespace

std::string truthKey(const Scenario& s) {
  // Everything that shapes the trajectory or the sample grid, exactly (%.17g); not the seed,
  // the sensor noise or the bias (they only enter resample()).
  std::string k =
      fmt::format("{}|{}|{}|{}|{:.17g}|{:.17g}|{:.17g}|{:.17g}|{}|{:.17g}|{}|{:.17g}", s.bike_file,
                  s.front_tyre_file, s.rear_tyre_file, s.bike.name, s.bike.mass, s.initial_speed,
                  s.duration, s.plant.step, s.plant.stop_on_lift_off, s.plant.v_min,
                  toString(s.manoeuvre.type), s.manoeuvre.excitation);
  const BikeParameters& b = s.bike;
  for (double v :
       {b.wheelbase, b.cg_to_rear, b.cg_height, b.inertia_front, b.inertia_rear, b.radius_front,
        b.radius_rear, b.drag_area, b.air_density, b.rolling_resistance, b.gravity}) {
    k += fmt::format(",{:.17g}", v);
  }
  for (const MfTyre* t : {&s.front_tyre, &s.rear_tyre}) {
    k += fmt::format("|{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g},{:.17g}", t->lfzo, t->lcx,
                     t->lmux, t->lex, t->lkx, t->lhx, t->lvx);
  }
  for (const FrictionStep& f : s.friction) k += fmt::format("|{:.17g}:{:.17g}", f.t, f.lambda_mux);
  for (const TyreScalingPoint& p : s.tyre_schedule) {
    k += fmt::format("|tyre {:.17g}:{}:{}:{:.17g}", p.t, p.tyre, p.factor, p.value);
  }
  const SawtoothOptions& w = s.manoeuvre.sawtooth;
  k += fmt::format("|saw {:.17g},{:.17g},{},{:.17g},{:.17g},{:.17g},{:.17g},{},{:.17g},{}",
                   w.segment, w.wheelie_margin, w.drag_compensation, w.drag_factor, w.speed_gain,
                   w.max_compensation, w.tolerance, w.max_iterations, w.start_delay,
                   w.ramp_friction == RampFriction::kLowest ? "lowest" : "end");
  const BrakingOptions& br = s.manoeuvre.braking;
  k += fmt::format("|brake {:.17g},{:.17g},{:.17g}", br.start, br.ramp, br.torque);
  k += fmt::format("|speed {:.17g},{:.17g}", s.manoeuvre.constant_speed.speed,
                   s.manoeuvre.constant_speed.gain);
  k += fmt::format("|rate {:.17g}|{}", s.sensors.rate, s.manoeuvre.torque_file);
  // Production knobs that shape the trajectory, only when set (keys of other scenarios stay).
  if (s.radius_error.any()) {
    k += fmt::format("|radius {:.17g},{:.17g}", s.radius_error.front, s.radius_error.rear);
  }
  if (!s.road.flat()) {
    k += "|road";
    for (const GradePoint& p : s.road.points())
      k += fmt::format(" {:.17g}:{:.17g}", p.t, p.percent);
  }
  return k;
}

SimulationResult simulate(const Scenario& scenario) {
  SensorModel sensors(scenario.sensors, scenario.seed, scenario.sensorEnvironment());
  return run(scenario, &sensors);
}

SimulationResult simulateTruth(const Scenario& scenario) { return run(scenario, nullptr); }

bool resamplingIsExact(const Scenario& scenario) {
  const bool torque_noise =
      scenario.sensors.torque_noise_front != 0.0 || scenario.sensors.torque_noise_rear != 0.0;
  return !torque_noise || scenario.manoeuvre.isOpenLoop();
}

SimulationResult resample(const Scenario& scenario, const SimulationResult& truth,
                          std::uint64_t seed) {
  if (!resamplingIsExact(scenario)) {
    throw std::invalid_argument(fmt::format(
        "resample: scenario '{}' has torque noise (T1 {:g}, T2 {:g} N m) and the closed-loop "
        "manoeuvre '{}': run simulate() for each seed",
        scenario.name, scenario.sensors.torque_noise_front, scenario.sensors.torque_noise_rear,
        toString(scenario.manoeuvre.type)));
  }
  if (!truth.noise_free) {
    throw std::invalid_argument(
        "resample: expected the noise-free result of simulateTruth(), got a simulate() result");
  }
  if (truth.truth_key != truthKey(scenario)) {
    throw std::invalid_argument(
        "resample: the truth was simulated for another scenario (bike, tyres, speed, duration, "
        "step, manoeuvre, excitation, friction or sensor rate differ)");
  }
  if (truth.log.samples.size() != truth.log.truth.size()) {
    throw std::invalid_argument("resample: the truth log has samples and truth of unequal length");
  }
  // Everything but the samples is the truth's (trajectory, events, segments, statistics).
  SimulationResult r = truth;
  r.noise_free = false;
  r.log.samples =
      applySensors(scenario.sensors, truth.log.samples, seed, scenario.sensorEnvironment());
  return r;
}

std::vector<Sample> applySensors(const SensorOptions& options, const std::vector<Sample>& exact,
                                 std::uint64_t seed, const SensorEnvironment& environment) {
  SensorModel sensors(options, seed, environment);
  std::vector<Sample> out;
  out.reserve(exact.size());
  // The same calls in the same order as simulate(): bit-identical readings.
  for (const Sample& s : exact) {
    out.push_back(sensors.measure(s.t, s.T1, s.T2, s.ax, s.omega1, s.omega2));
  }
  return out;
}

std::string formatSummary(const Scenario& s, const SimulationResult& r) {
  namespace fs = std::filesystem;
  std::string out;
  auto line = [&out](const std::string& text) { out += text + "\n"; };
  line(fmt::format("scenario   {}{}", s.name, s.source.empty() ? "" : " (" + s.source + ")"));
  line(fmt::format("bike       {}: m = {:.1f} kg, p = {:.3f} m, b = {:.3f} m, h = {:.3f} m",
                   s.bike.name, s.bike.mass, s.bike.wheelbase, s.bike.cg_to_rear,
                   s.bike.cg_height));
  line(fmt::format("tyres      {} / {}", fs::path(s.front_tyre_file).filename().string(),
                   fs::path(s.rear_tyre_file).filename().string()));
  // Scaling factors other than 1 (a plant/estimator mismatch knob): shown, never hidden.
  std::string scaled;
  for (const char* name : {"LFZO", "LCX", "LEX", "LKX", "LHX", "LVX"}) {
    const double f = s.front_tyre.scaling(name), r = s.rear_tyre.scaling(name);
    if (f != 1.0 || r != 1.0) scaled += fmt::format(" {} {:g}/{:g}", name, f, r);
  }
  if (!scaled.empty()) line("scaling   " + scaled + " (front/rear)");
  // Production-bike errors (docs/sensors.md): shown when set, never hidden.
  std::string errors;
  auto add = [&errors](const std::string& text) { errors += (errors.empty() ? "" : "; ") + text; };
  for (const auto& [ring, wheel] : {std::make_pair(&s.sensors.tone_ring_front, "front"),
                                    std::make_pair(&s.sensors.tone_ring_rear, "rear")}) {
    if (ring->enabled()) {
      add(fmt::format("{} tone ring {} teeth at {:g} Hz, +{:g} ms", wheel, ring->teeth, ring->rate,
                      ring->latency * 1e3));
    }
  }
  const AccelerometerOptions& acc = s.sensors.accelerometer;
  if (acc.hasErrors()) {
    add(fmt::format("a_x scale {:+g} %, pitch {:g} deg, {} engine orders", acc.scale_error * 100,
                    acc.mounting_pitch * 180.0 / 3.14159265358979323846, acc.orders.size()));
  }
  const TorqueErrorOptions& q = s.sensors.torque_error;
  if (q.hasErrors()) {
    add(fmt::format("T1 x{:g} lag {:g} ms, T2 x{:g} lag {:g} ms", q.front_gain, q.front_lag * 1e3,
                    q.rear_gain, q.rear_lag * 1e3));
  }
  if (s.radius_error.any()) {
    add(fmt::format("radius {:+g} % / {:+g} %", s.radius_error.front * 100,
                    s.radius_error.rear * 100));
  }
  if (!s.road.flat()) {
    double lo = 0.0, hi = 0.0;
    for (const GradePoint& p : s.road.points()) {
      lo = std::min(lo, p.percent);
      hi = std::max(hi, p.percent);
    }
    add(fmt::format("grade {:g} .. {:g} %", lo, hi));
  }
  if (!errors.empty()) line("errors     " + errors);
  line(
      fmt::format("run        {:.3f} s of {:.3f} s simulated{}, h = {:g} ms, {} samples at {:g} "
                  "Hz, seed {}",
                  r.t_end, s.duration, r.stopped_early ? " (STOPPED EARLY)" : "",
                  s.plant.step * 1e3, r.log.samples.size(), s.sensors.rate, s.seed));
  if (!r.log.truth.empty()) {
    line(fmt::format("speed      min {:.2f}  max {:.2f} m/s  (start {:.2f}, end {:.2f})", r.v_min,
                     r.v_max, r.log.truth.front().vx, r.log.truth.back().vx));
  }
  const double lambda0 = FrictionSchedule(s.friction).at(0.0);
  line(fmt::format("friction   mu_max = {:.4f} x lambda_mux; lambda_mux(0) = {:.2f}; {} step{}",
                   r.mu_reference, lambda0, r.friction_steps.size(),
                   r.friction_steps.size() == 1 ? "" : "s"));
  std::string steps;
  for (std::size_t i = 0; i < r.friction_steps.size(); ++i) {
    const FrictionChange& f = r.friction_steps[i];
    steps += fmt::format("  {:8.3f} s: {:.2f} -> {:.2f}", f.t, f.lambda_before, f.lambda_after);
    if (i % 3 == 2 || i + 1 == r.friction_steps.size()) {
      line("          " + steps);
      steps.clear();
    }
  }
  std::string man = fmt::format("manoeuvre  {}", toString(s.manoeuvre.type));
  if (s.manoeuvre.usesExcitation()) man += fmt::format(", e = {:.3f}", s.manoeuvre.excitation);
  if (s.manoeuvre.type == ManoeuvreType::kSawtooth) {
    man += fmt::format(", {:g} s segments", s.manoeuvre.sawtooth.segment);
    if (s.manoeuvre.sawtooth.start_delay > 0.0) {
      man += fmt::format(", first ramp after a {:g} s lead-in", s.manoeuvre.sawtooth.start_delay);
    }
    if (s.manoeuvre.sawtooth.ramp_friction == RampFriction::kLowest) {
      man += ", ramps aim at their lowest friction";
    }
  }
  line(man);
  if (!r.segments.empty()) {
    int complete = 0, capped = 0, unconverged = 0;
    double e_lo = 1e300, e_hi = -1e300;
    for (const auto& g : r.segments) {
      if (!g.complete) continue;
      ++complete;
      if (g.capped) {
        ++capped;
        continue;
      }
      if (!g.converged) ++unconverged;
      e_lo = std::min(e_lo, g.excitation);
      e_hi = std::max(e_hi, g.excitation);
    }
    line(fmt::format(
        "segments   {} complete, {} capped at {:.2f} x wheelie/stoppie limit, {} not "
        "converged",
        complete, capped,
        s.manoeuvre.type == ManoeuvreType::kSawtooth ? s.manoeuvre.sawtooth.wheelie_margin : 0.95,
        unconverged));
    line(fmt::format(
        "           per-tyre e = |mu_i| / (lambda mu_peak,i) at the ramp ends, uncapped: "
        "{}",
        complete > capped ? fmt::format("{:.4f} .. {:.4f}", e_lo, e_hi) : "-"));
    line("max|mu_i|/mu_max at each ramp end (D drive, B brake, * capped, ? incomplete):");
    std::string row;
    int in_row = 0;
    for (const auto& g : r.segments) {
      if (in_row == 0) row = fmt::format("  {:6.1f} s ", g.t_start);
      row += fmt::format(" {}{}{}", g.kind == SegmentKind::kDrive ? 'D' : 'B',
                         g.complete ? fmt::format("{:.2f}", g.excitation_log) : "----",
                         g.capped ? '*' : (g.complete ? ' ' : '?'));
      if (++in_row == 10) {
        line(row);
        in_row = 0;
      }
    }
    if (in_row > 0) line(row);
  }
  if (r.events.empty()) {
    line("events     none (no wheelie, stoppie or wheel lock)");
  } else {
    std::string ev;
    int shown = 0;
    for (const auto& e : r.events) {
      if (shown++ == 6) {
        ev += fmt::format("; ... ({} events in all)", r.events.size());
        break;
      }
      ev +=
          fmt::format("{}{} wheel {} at {:.3f} s (v = {:.2f} m/s, {:.3f} s long)",
                      ev.empty() ? "" : "; ", toString(e.type), e.wheel, e.t, e.vx, e.t_end - e.t);
    }
    line("events     " + ev);
  }
  return out;
}

}  // namespace motomu

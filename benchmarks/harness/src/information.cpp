/// @file information.cpp
/// The posterior Cramer-Rao bound of a friction step (information.hpp, docs/information.md).
#include "motomu/harness/information.hpp"

#include <algorithm>
#include <cmath>

#include "motomu/simulation/scenario.hpp"

namespace motomu::harness {

namespace {
constexpr double kTimeTol = 1e-9;  ///< s, as in the metrics
using Ad = AdScalar<kInformationStates>;
}  // namespace

void InformationOptions::validate() const {
  if (!(band > 0.0 && band < 1.0)) throw std::invalid_argument("information: band in (0, 1)");
  for (const auto& [v, name] :
       {std::pair{prior_sigma_mu, "prior_sigma_mu"}, std::pair{prior_sigma_vx, "prior_sigma_vx"},
        std::pair{prior_sigma_omega, "prior_sigma_omega"},
        std::pair{noise_floor_ax, "noise_floor_ax"},
        std::pair{noise_floor_omega, "noise_floor_omega"}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("information: ") + name + " must be > 0");
    }
  }
}

void lineariseFrictionModel(const FrictionModel& model, const PlantState<double>& x, double mu,
                            const WheelTorques& u, const OperatingPoint& op, double dt,
                            int substeps, InformationMatrix* f, InformationJacobian* h) {
  PlantState<Ad> xa;
  for (int i = 0; i < kPlantStates; ++i) {
    xa(i) = Ad(x(i), kInformationStates, i);
  }
  const ModelParameters<Ad> th = modelParameters<Ad>(Ad(mu, kInformationStates, kPlantStates));
  const PlantState<Ad> next = model.step<Ad>(xa, th, u, op, dt, substeps);
  const ModelMeasurement<Ad> y = model.measurement<Ad>(xa, th, u, op);
  f->setZero();
  for (int i = 0; i < kPlantStates; ++i) f->row(i) = next(i).derivatives().transpose();
  (*f)(kPlantStates, kPlantStates) = 1.0;
  for (int i = 0; i < measurement::kN; ++i) h->row(i) = y(i).derivatives().transpose();
}

InformationTrace informationTrace(const FrictionModel& model, const MeasurementLog& log,
                                  std::size_t begin, std::size_t end, double t_s, double mu,
                                  const SensorChannels& noise, const InformationOptions& options) {
  options.validate();
  if (!log.hasTruth()) throw std::invalid_argument("informationTrace: the log has no truth");
  end = std::min(end, log.samples.size());
  Eigen::Vector4d prior;
  prior << options.prior_sigma_vx, options.prior_sigma_omega, options.prior_sigma_omega,
      options.prior_sigma_mu;
  CrbRecursion<kInformationStates, measurement::kN> crb(prior);
  Eigen::Vector3d sigma;
  sigma << std::max(noise.ax, options.noise_floor_ax),
      std::max(noise.omega1, options.noise_floor_omega),
      std::max(noise.omega2, options.noise_floor_omega);
  InformationTrace out;
  const double target = options.band * mu;
  InformationMatrix f;
  InformationJacobian h;
  for (std::size_t k = begin; k < end; ++k) {
    const Sample& s = log.samples[k];
    const TruthSample& tr = log.truth[k];
    PlantState<double> x(tr.vx, tr.omega1, tr.omega2);
    const WheelTorques u{s.T1, s.T2};
    const OperatingPoint op = model.operatingPoint(WheelLoads<double>{tr.fz1, tr.fz2});
    const bool last = k + 1 >= log.samples.size();
    const double dt = last ? 0.0 : log.samples[k + 1].t - s.t;
    const int n = model.substeps(std::max(dt, 1e-6), op, tr.vx);
    const bool usable = std::isfinite(s.T1) && std::isfinite(s.T2) && x.allFinite() &&
                        std::isfinite(tr.fz1) && std::isfinite(tr.fz2);
    if (usable) {
      lineariseFrictionModel(model, x, mu, u, op, std::max(dt, 0.0), n, &f, &h);
      crb.update(h, sigma);
    }
    const double sig = crb.sigma(kPlantStates + theta::kMu);
    out.t.push_back(s.t);
    out.sigma_mu.push_back(sig);
    if (!out.delay_s && 2.0 * sig <= target) {
      out.delay_s = std::max(0.0, s.t - t_s);
      if (options.stop_at_delay) break;
    }
    if (!last && usable) crb.predict(f);
  }
  return out;
}

std::vector<std::optional<double>> informationDelays(const FrictionModel& model,
                                                     const MeasurementLog& log,
                                                     const std::vector<double>& step_times,
                                                     const SensorChannels& noise,
                                                     const InformationOptions& options) {
  std::vector<std::optional<double>> out(step_times.size());
  const auto& smp = log.samples;
  if (smp.empty() || !log.hasTruth()) return out;
  auto firstAtOrAfter = [&](double ts) {
    return static_cast<std::size_t>(
        std::lower_bound(smp.begin(), smp.end(), ts - kTimeTol,
                         [](const Sample& a, double t) { return a.t < t; }) -
        smp.begin());
  };
  for (std::size_t k = 0; k < step_times.size(); ++k) {
    const double ts = step_times[k];
    if (ts <= smp.front().t + kTimeTol || ts > smp.back().t + kTimeTol) continue;
    const std::size_t b = firstAtOrAfter(ts);
    const std::size_t e =
        k + 1 < step_times.size() ? firstAtOrAfter(step_times[k + 1]) : smp.size();
    if (b >= e) continue;
    out[k] = informationTrace(model, log, b, e, ts, log.truth[b].mu_max, noise, options).delay_s;
  }
  return out;
}

FrictionModel informationModel(const Scenario& sc) {
  EstimatorModel m;
  m.bike = sc.bike;
  m.bike.radius_front *= 1.0 + sc.radius_error.front;
  m.bike.radius_rear *= 1.0 + sc.radius_error.rear;
  MfTyre front = sc.front_tyre, rear = sc.rear_tyre;
  front.setScaling("LMUX", 1.0);
  rear.setScaling("LMUX", 1.0);
  m.front = SimplifiedMf::fromTyre(front);
  m.rear = SimplifiedMf::fromTyre(rear);
  m.v_min = sc.plant.v_min;
  return FrictionModel(m, FrictionModelSettings{});
}

SensorChannels informationNoise(const Scenario& sc) {
  SensorChannels n = sc.sensors.noise;
  const double q = 1.0 / std::sqrt(12.0);
  if (sc.sensors.tone_ring_front.teeth > 0) {
    n.omega1 = std::max(n.omega1, sc.sensors.tone_ring_front.signal_resolution * q);
  }
  if (sc.sensors.tone_ring_rear.teeth > 0) {
    n.omega2 = std::max(n.omega2, sc.sensors.tone_ring_rear.signal_resolution * q);
  }
  return n;
}

}  // namespace motomu::harness

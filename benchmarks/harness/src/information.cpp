/// @file information.cpp
/// The posterior Cramer-Rao bound of a friction step (information.hpp, docs/information.md).
#include "motomu/harness/information.hpp"

#include <Eigen/Eigenvalues>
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
  if (!(stiffness_random_walk >= 0.0) || !std::isfinite(stiffness_random_walk)) {
    throw std::invalid_argument("information: stiffness_random_walk must be >= 0");
  }
  for (const auto& [v, name] :
       {std::pair{prior_sigma_mu, "prior_sigma_mu"}, std::pair{prior_sigma_vx, "prior_sigma_vx"},
        std::pair{prior_sigma_omega, "prior_sigma_omega"},
        std::pair{noise_floor_ax, "noise_floor_ax"},
        std::pair{noise_floor_omega, "noise_floor_omega"},
        std::pair{prior_sigma_k, "prior_sigma_k"},
        std::pair{prior_sigma_ax_offset, "prior_sigma_ax_offset"}}) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("information: ") + name + " must be > 0");
    }
  }
}

void lineariseFrictionModel(const FrictionModel& model, const PlantState<double>& x, double mu,
                            const WheelTorques& u, const OperatingPoint& op, double dt,
                            int substeps, InformationMatrix* f, InformationJacobian* h) {
  lineariseFrictionModel(model, x, modelParameters(mu), u, op, dt, substeps, f, h);
}

void lineariseFrictionModel(const FrictionModel& model, const PlantState<double>& x,
                            const ModelParameters<double>& theta, const WheelTorques& u,
                            const OperatingPoint& op, double dt, int substeps, InformationMatrix* f,
                            InformationJacobian* h) {
  PlantState<Ad> xa;
  for (int i = 0; i < kPlantStates; ++i) {
    xa(i) = Ad(x(i), kInformationStates, i);
  }
  ModelParameters<Ad> th;
  for (int i = 0; i < theta::kCount; ++i) th(i) = Ad(theta(i));
  th(theta::kMu) = Ad(theta(theta::kMu), kInformationStates, kPlantStates);
  const PlantState<Ad> next = model.step<Ad>(xa, th, u, op, dt, substeps);
  const ModelMeasurement<Ad> y = model.measurement<Ad>(xa, th, u, op);
  f->setZero();
  for (int i = 0; i < kPlantStates; ++i) f->row(i) = next(i).derivatives().transpose();
  (*f)(kPlantStates, kPlantStates) = 1.0;
  for (int i = 0; i < measurement::kN; ++i) h->row(i) = y(i).derivatives().transpose();
}

template <int N>
void lineariseWithSlowUnknowns(const FrictionModel& model, const PlantState<double>& x,
                               const ModelParameters<double>& theta, const WheelTorques& u,
                               const OperatingPoint& op, double dt, int substeps,
                               Eigen::Matrix<double, N, N>* f,
                               Eigen::Matrix<double, measurement::kN, N>* h) {
  static_assert(N > kPlantStates && N - kPlantStates <= theta::kCount, "N: states + parameters");
  using A = AdScalar<N>;
  constexpr int p = N - kPlantStates;
  PlantState<A> xa;
  for (int i = 0; i < kPlantStates; ++i) xa(i) = A(x(i), N, i);
  ModelParameters<A> th;
  for (int i = 0; i < theta::kCount; ++i) {
    th(i) = i < p ? A(theta(i), N, kPlantStates + i) : A(theta(i));
  }
  const PlantState<A> next = model.step<A>(xa, th, u, op, dt, substeps);
  const ModelMeasurement<A> y = model.measurement<A>(xa, th, u, op);
  f->setZero();
  for (int i = 0; i < kPlantStates; ++i) f->row(i) = next(i).derivatives().transpose();
  for (int i = kPlantStates; i < N; ++i) (*f)(i, i) = 1.0;
  for (int i = 0; i < measurement::kN; ++i) h->row(i) = y(i).derivatives().transpose();
}

template void lineariseWithSlowUnknowns<6>(const FrictionModel&, const PlantState<double>&,
                                           const ModelParameters<double>&, const WheelTorques&,
                                           const OperatingPoint&, double, int,
                                           Eigen::Matrix<double, 6, 6>*,
                                           Eigen::Matrix<double, measurement::kN, 6>*);
template void lineariseWithSlowUnknowns<7>(const FrictionModel&, const PlantState<double>&,
                                           const ModelParameters<double>&, const WheelTorques&,
                                           const OperatingPoint&, double, int,
                                           Eigen::Matrix<double, 7, 7>*,
                                           Eigen::Matrix<double, measurement::kN, 7>*);

namespace {
/// theta at the truth of sample time t: mu_max, k_i(t) from `stiffness` (1 without), the rest
/// nominal (b = 0).
ModelParameters<double> truthParameters(double mu, const StiffnessTruth& stiffness, double t) {
  if (!stiffness) return modelParameters(mu);
  const std::array<double, 2> k = stiffness(t);
  return modelParameters(mu, k[0], k[1]);
}

/// The symmetric part of `p`, unless it is not positive definite: then with its eigenvalues
/// floored at 1e-12 of the largest (and at 1e-300). Rounding in a long recursion may leave a
/// tiny negative one in a block whose entries span many orders of magnitude.
template <int M>
Eigen::Matrix<double, M, M> positiveDefinite(const Eigen::Matrix<double, M, M>& p) {
  const Eigen::Matrix<double, M, M> sym = 0.5 * (p + p.transpose());
  if (Eigen::LLT<Eigen::Matrix<double, M, M>>(sym).info() == Eigen::Success) return sym;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, M, M>> eig(sym);
  Eigen::Matrix<double, M, 1> v = eig.eigenvalues();
  const double floor = std::max(1e-300, 1e-12 * v.cwiseAbs().maxCoeff());
  v = v.cwiseMax(floor);
  return eig.eigenvectors() * v.asDiagonal() * eig.eigenvectors().transpose();
}

/// The measurement noise sigmas with the floors of the options.
Eigen::Vector3d noiseSigmas(const SensorChannels& noise, const InformationOptions& options) {
  Eigen::Vector3d sigma;
  sigma << std::max(noise.ax, options.noise_floor_ax),
      std::max(noise.omega1, options.noise_floor_omega),
      std::max(noise.omega2, options.noise_floor_omega);
  return sigma;
}
}  // namespace

InformationTrace informationTrace(const FrictionModel& model, const MeasurementLog& log,
                                  std::size_t begin, std::size_t end, double t_s, double mu,
                                  const SensorChannels& noise, const InformationOptions& options,
                                  const StiffnessTruth& stiffness) {
  options.validate();
  if (!log.hasTruth()) throw std::invalid_argument("informationTrace: the log has no truth");
  end = std::min(end, log.samples.size());
  Eigen::Vector4d prior;
  prior << options.prior_sigma_vx, options.prior_sigma_omega, options.prior_sigma_omega,
      options.prior_sigma_mu;
  CrbRecursion<kInformationStates, measurement::kN> crb(prior);
  const Eigen::Vector3d sigma = noiseSigmas(noise, options);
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
      if (stiffness) {
        lineariseFrictionModel(model, x, truthParameters(mu, stiffness, s.t), u, op,
                               std::max(dt, 0.0), n, &f, &h);
      } else {
        lineariseFrictionModel(model, x, mu, u, op, std::max(dt, 0.0), n, &f, &h);
      }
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
                                                     const InformationOptions& options,
                                                     const StiffnessTruth& stiffness) {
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
    out[k] = informationTrace(model, log, b, e, ts, log.truth[b].mu_max, noise, options, stiffness)
                 .delay_s;
  }
  return out;
}

namespace {
/// informationDelaysUnknownTyre with N = 6 (k_1, k_2) or 7 (and b) entries of z.
template <int N>
UnknownTyreInformation unknownTyreBound(const FrictionModel& model, const MeasurementLog& log,
                                        const std::vector<double>& step_times,
                                        const SensorChannels& noise,
                                        const InformationOptions& options,
                                        const StiffnessTruth& stiffness, bool keep_trace) {
  using Matrix = Eigen::Matrix<double, N, N>;
  constexpr int kStates = kInformationStates;  // v_x, omega_1, omega_2, mu_max: restarted
  UnknownTyreInformation out;
  out.delay_s.assign(step_times.size(), std::nullopt);
  out.sigma_k_at_step.assign(step_times.size(), {NAN, NAN});
  const auto& smp = log.samples;
  if (smp.empty()) return out;
  // First sample of each observable step's window (the windows of informationDelays); a step
  // whose window is empty (the next step at the same sample) starts none.
  std::vector<std::size_t> begin(step_times.size(), smp.size());
  for (std::size_t k = 0; k < step_times.size(); ++k) {
    const double ts = step_times[k];
    if (ts <= smp.front().t + kTimeTol || ts > smp.back().t + kTimeTol) continue;
    begin[k] = static_cast<std::size_t>(
        std::lower_bound(smp.begin(), smp.end(), ts - kTimeTol,
                         [](const Sample& a, double t) { return a.t < t; }) -
        smp.begin());
  }
  for (std::size_t k = 0; k + 1 < step_times.size(); ++k) {
    if (begin[k] < smp.size() && begin[k + 1] <= begin[k]) begin[k] = smp.size();
  }
  Eigen::Matrix<double, N, 1> prior;
  prior.template head<kStates>() << options.prior_sigma_vx, options.prior_sigma_omega,
      options.prior_sigma_omega, options.prior_sigma_mu;
  prior(kStates) = prior(kStates + 1) = options.prior_sigma_k;
  if constexpr (N > kStates + 2) prior(kStates + 2) = options.prior_sigma_ax_offset;
  const Matrix prior_cov = prior.array().square().matrix().asDiagonal();
  CrbRecursion<N, measurement::kN> crb(prior);
  const Eigen::Vector3d sigma = noiseSigmas(noise, options);
  Matrix f;
  Eigen::Matrix<double, measurement::kN, N> h;
  int window = -1;  // step index of the current window (-1: the initial window)
  std::size_t next = 0;
  double mu = log.truth.front().mu_max, target = 0.0, t_s = 0.0;
  for (std::size_t i = 0; i < smp.size(); ++i) {
    while (next < step_times.size() && begin[next] <= i) {
      if (begin[next] == i) {
        // A new window: mu_max and the states restart from their priors; the slow unknowns
        // keep what the data before t_s said about them (or restart too).
        const Matrix& p = crb.covariance();
        out.sigma_k_at_step[next] = {std::sqrt(std::max(p(kStates, kStates), 0.0)),
                                     std::sqrt(std::max(p(kStates + 1, kStates + 1), 0.0))};
        Matrix q = prior_cov;
        if (options.carry_slow_unknowns) {
          q.template bottomRightCorner<N - kStates, N - kStates>() = positiveDefinite<N - kStates>(
              p.template bottomRightCorner<N - kStates, N - kStates>());
        }
        crb = CrbRecursion<N, measurement::kN>::fromCovariance(q);
        window = static_cast<int>(next);
        t_s = step_times[next];
        mu = log.truth[i].mu_max;
        target = options.band * mu;
      }
      ++next;
    }
    const Sample& s = smp[i];
    const TruthSample& tr = log.truth[i];
    const PlantState<double> x(tr.vx, tr.omega1, tr.omega2);
    const WheelTorques u{s.T1, s.T2};
    const OperatingPoint op = model.operatingPoint(WheelLoads<double>{tr.fz1, tr.fz2});
    const bool last = i + 1 >= smp.size();
    const double dt = last ? 0.0 : smp[i + 1].t - s.t;
    const int n = model.substeps(std::max(dt, 1e-6), op, tr.vx);
    const bool usable = std::isfinite(s.T1) && std::isfinite(s.T2) && x.allFinite() &&
                        std::isfinite(tr.fz1) && std::isfinite(tr.fz2);
    if (usable) {
      lineariseWithSlowUnknowns<N>(model, x, truthParameters(mu, stiffness, s.t), u, op,
                                   std::max(dt, 0.0), n, &f, &h);
      crb.update(h, sigma);
    }
    const double sig = crb.sigma(kPlantStates + theta::kMu);
    if (keep_trace) {
      out.t.push_back(s.t);
      out.sigma_mu.push_back(sig);
    }
    if (window >= 0 && !out.delay_s[window] && 2.0 * sig <= target) {
      out.delay_s[window] = std::max(0.0, s.t - t_s);
    }
    if (!last && usable) {
      crb.predict(f);
      if (options.stiffness_random_walk > 0.0) {
        crb.addProcessNoise(kStates, options.stiffness_random_walk * dt);
        crb.addProcessNoise(kStates + 1, options.stiffness_random_walk * dt);
      }
    }
  }
  return out;
}
}  // namespace

UnknownTyreInformation informationDelaysUnknownTyre(
    const FrictionModel& model, const MeasurementLog& log, const std::vector<double>& step_times,
    const SensorChannels& noise, const InformationOptions& options, const StiffnessTruth& stiffness,
    bool keep_trace) {
  options.validate();
  if (!log.hasTruth()) {
    throw std::invalid_argument("informationDelaysUnknownTyre: the log has no truth");
  }
  return options.unknown_ax_offset
             ? unknownTyreBound<kInformationStates + 3>(model, log, step_times, noise, options,
                                                        stiffness, keep_trace)
             : unknownTyreBound<kInformationStates + 2>(model, log, step_times, noise, options,
                                                        stiffness, keep_trace);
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

StiffnessTruth informationStiffness(const Scenario& sc) {
  const TyreScalingSchedule schedule(sc.tyre_schedule);
  bool scheduled = false;
  for (const TyreScalingPoint& p : schedule.points()) scheduled = scheduled || p.factor == "LKX";
  if (!scheduled) return {};
  const double lkx[2] = {sc.front_tyre.lkx, sc.rear_tyre.lkx};
  return [schedule, lkx0 = lkx[0], lkx1 = lkx[1]](double t) {
    std::array<double, 2> k{1.0, 1.0};
    const double v0 = schedule.at(t, "front", "LKX"), v1 = schedule.at(t, "rear", "LKX");
    if (std::isfinite(v0) && lkx0 > 0.0) k[0] = v0 / lkx0;
    if (std::isfinite(v1) && lkx1 > 0.0) k[1] = v1 / lkx1;
    return k;
  };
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

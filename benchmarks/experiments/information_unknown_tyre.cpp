/// @file information_unknown_tyre.cpp
/// Offline experiment: the information bound with the tyre known and unknown
/// (docs/information.md, "The tyre unknown") on the noise-free truth of scenarios at given
/// excitations: per friction step the information delay with the tyre known, with k_1, k_2
/// unknown constants learnt from the whole log (the harness's info_delay_unknown_tyre_s), with
/// them restarted at every step, and with the accelerometer offset unknown too; sigma_CRLB of
/// k_1, k_2 carried into each step; the CPU time of each bound (and of the simulation).
///
///   experiment_information_unknown_tyre SCENARIO.yaml [...] [--excitations 0.4,0.6,0.8]
///                                       [--prior-k 0.15] [--start-delay S] [--q-k Q]
/// (--q-k: the tyre-unknown column with a random walk of k, q in 1/s)
#include <time.h>

#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "motomu/harness/information.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace {

using namespace motomu;
using namespace motomu::harness;
/// CPU seconds of this process (the machine may be loaded: wall time would mislead).
double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::string cell(const std::optional<double>& v) {
  if (!v) return "none";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", *v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::vector<double> excitations{0.4, 0.6, 0.8};
  double prior_k = 0.15, start_delay = 0.0, q_k = 0.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--excitations" && i + 1 < argc) {
      excitations.clear();
      std::stringstream ss(argv[++i]);
      std::string item;
      while (std::getline(ss, item, ',')) excitations.push_back(std::stod(item));
    } else if (a == "--prior-k" && i + 1 < argc) {
      prior_k = std::stod(argv[++i]);
    } else if (a == "--q-k" && i + 1 < argc) {
      q_k = std::stod(argv[++i]);
    } else if (a == "--start-delay" && i + 1 < argc) {
      start_delay = std::stod(argv[++i]);
    } else {
      files.push_back(a);
    }
  }
  if (files.empty()) {
    std::fprintf(stderr,
                 "usage: experiment_information_unknown_tyre SCENARIO.yaml [...] "
                 "[--excitations 0.4,0.6,0.8] [--prior-k 0.15] [--start-delay S] [--q-k Q]\n");
    return 2;
  }
  for (const std::string& file : files) {
    for (double e : excitations) {
      Scenario sc = Scenario::fromYamlFile(file);
      sc.setExcitation(e);
      if (start_delay > 0.0) {
        sc.manoeuvre.sawtooth.start_delay = start_delay;
        sc.manoeuvre.sawtooth.ramp_friction = RampFriction::kLowest;
      }
      double t0 = cpuSeconds();
      const SimulationResult sim = simulateTruth(sc);
      const double t_sim = (cpuSeconds() - t0);
      std::vector<double> steps;
      double lambda = 1.0;
      for (const auto& f : sc.friction) {
        if (f.t <= 0.0) {
          lambda = f.lambda_mux;
          continue;
        }
        if (f.t > sc.duration) break;
        if (f.lambda_mux != lambda) steps.push_back(f.t);
        lambda = f.lambda_mux;
      }
      const FrictionModel model = informationModel(sc);
      const SensorChannels noise = informationNoise(sc);
      const StiffnessTruth k = informationStiffness(sc);
      InformationOptions known, carried, fresh, offset;
      carried.prior_sigma_k = fresh.prior_sigma_k = offset.prior_sigma_k = prior_k;
      fresh.carry_slow_unknowns = false;
      carried.stiffness_random_walk = q_k;
      offset.unknown_ax_offset = true;
      t0 = cpuSeconds();
      const auto d_known = informationDelays(model, sim.log, steps, noise, known, k);
      const double t_known = (cpuSeconds() - t0);
      t0 = cpuSeconds();
      const auto d_carried = informationDelaysUnknownTyre(model, sim.log, steps, noise, carried, k);
      const double t_carried = (cpuSeconds() - t0);
      const auto d_fresh = informationDelaysUnknownTyre(model, sim.log, steps, noise, fresh, k);
      t0 = cpuSeconds();
      const auto d_offset = informationDelaysUnknownTyre(model, sim.log, steps, noise, offset, k);
      const double t_offset = (cpuSeconds() - t0);
      std::printf(
          "%s e = %.2f: %zu samples; CPU: simulation %.3f s, known-tyre bound %.4f s, "
          "unknown tyre %.3f s, with the a_x offset %.3f s\n",
          sc.name.c_str(), e, sim.log.samples.size(), t_sim, t_known, t_carried, t_offset);
      std::printf(
          "  step t [s] | known | tyre unknown | restarted per step | + a_x offset | "
          "sigma k1, k2 carried in\n");
      for (std::size_t j = 0; j < steps.size(); ++j) {
        std::printf("  %10.2f | %s | %s | %s | %s | %.2e, %.2e\n", steps[j],
                    cell(d_known[j]).c_str(), cell(d_carried.delay_s[j]).c_str(),
                    cell(d_fresh.delay_s[j]).c_str(), cell(d_offset.delay_s[j]).c_str(),
                    d_carried.sigma_k_at_step[j][0], d_carried.sigma_k_at_step[j][1]);
      }
    }
  }
  return 0;
}

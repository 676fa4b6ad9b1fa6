/// @file slow_parameters.cpp
/// Offline experiment: the slow estimator of the two-timescale estimator (docs/two_timescale.md)
/// alone on simulated logs, for choosing its options on training scenarios: per solve the
/// estimated k_1, k_2 (and b, rho, c_i) with their stds, Ipopt iterations and the solve's CPU;
/// per variant |k_i / LKX_i - 1| at given times and the slow part's cost as a fraction of real
/// time (process CPU of the solving updates over the simulated duration).
///
///   experiment_slow_parameters SCENARIO.yaml [--excitation E] [--seed S] [--duration T]
///       [--model MODEL_YAML] [--at t1,t2,...] [--quiet] -- 'SLOW OPTIONS YAML' ...
///
/// MODEL_YAML is an estimator `model:` mapping as YAML text (default: the mhe-fitted model,
/// simplified_mf_file data/tyres/simplified_sport_tourer.yaml). Each variant is a `slow:`
/// mapping in YAML text ('{}' for the defaults).
#include "motomu/mhe/slow_parameters.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/core/data_dir.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/simulation/plant.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace {

using namespace motomu;

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

std::vector<double> parseList(const char* s) {
  std::vector<double> out;
  std::string item;
  for (const char* p = s;; ++p) {
    if (*p == ',' || *p == '\0') {
      if (!item.empty()) out.push_back(std::stod(item));
      item.clear();
      if (*p == '\0') break;
    } else {
      item += *p;
    }
  }
  return out;
}

/// The plant tyre's LKX of wheel w (0 front, 1 rear) at t.
double plantLkx(const Scenario& sc, const TyreScalingSchedule& sched, int w, double t) {
  const double v = sched.at(t, w == 0 ? "front" : "rear", "LKX");
  return std::isfinite(v) ? v : (w == 0 ? sc.front_tyre.lkx : sc.rear_tyre.lkx);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s SCENARIO.yaml [options] -- 'SLOW YAML' ...\n", argv[0]);
    return 2;
  }
  const std::string scenario_file = argv[1];
  double excitation = -1.0, duration = -1.0;
  long seed = -1;
  bool quiet = false;
  std::string model_yaml =
      "{simplified_mf_file: " + dataPath("data/tyres/simplified_sport_tourer.yaml") + "}";
  std::vector<double> at = {30.0};
  std::vector<std::string> variants;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--excitation" && i + 1 < argc) {
      excitation = std::stod(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::stol(argv[++i]);
    } else if (a == "--duration" && i + 1 < argc) {
      duration = std::stod(argv[++i]);
    } else if (a == "--model" && i + 1 < argc) {
      model_yaml = argv[++i];
    } else if (a == "--at" && i + 1 < argc) {
      at = parseList(argv[++i]);
    } else if (a == "--quiet") {
      quiet = true;
    } else if (a == "--") {
      for (int j = i + 1; j < argc; ++j) variants.emplace_back(argv[j]);
      break;
    }
  }
  if (variants.empty()) variants.emplace_back("{}");
  try {
    Scenario sc = Scenario::fromYamlFile(scenario_file);
    if (excitation > 0) sc.setExcitation(excitation);
    if (seed >= 0) sc.seed = static_cast<std::uint64_t>(seed);
    if (duration > 0) sc.duration = duration;
    const SimulationResult sim = simulate(sc);
    const TyreScalingSchedule schedule(sc.tyre_schedule);
    const MeasurementLog& log = sim.log;
    const EstimatorModel model =
        EstimatorModel::fromConfig(ConfigMap(YAML::Load(model_yaml), "<model>"));
    std::printf("# %s e=%.2f seed=%lu duration=%.1f samples=%zu\n", sc.name.c_str(), excitation,
                static_cast<unsigned long>(sc.seed), sc.duration, log.samples.size());
    for (const std::string& v : variants) {
      const mhe::SlowParameterOptions o =
          mhe::SlowParameterOptions::fromConfig(ConfigMap(YAML::Load(v), "<variant>"));
      mhe::SlowParameterEstimator slow(model, o);
      std::printf("## variant %s\n", v.c_str());
      double cpu = 0.0;
      std::vector<double> k_at(2 * at.size(), NAN), lkx_at(2 * at.size(), NAN);
      std::vector<double> s_at(2 * at.size(), NAN);
      std::size_t next_at = 0;
      double max_err_after = 0.0;
      for (std::size_t j = 0; j < log.samples.size(); ++j) {
        const double c0 = cpuSeconds();
        const bool solved = slow.update(log.samples[j]);
        cpu += cpuSeconds() - c0;
        const double t = log.samples[j].t;
        const mhe::SlowParameterEstimate& e = slow.latest();
        const double l1 = plantLkx(sc, schedule, 0, t), l2 = plantLkx(sc, schedule, 1, t);
        while (next_at < at.size() && t >= at[next_at]) {
          for (int i = 0; i < 2; ++i) {
            k_at[2 * next_at + i] = e.parameters.value[i];
            s_at[2 * next_at + i] = e.sigma[i];
          }
          lkx_at[2 * next_at] = l1;
          lkx_at[2 * next_at + 1] = l2;
          ++next_at;
        }
        if (solved && e.available && t >= at.front()) {
          max_err_after = std::max({max_err_after, std::abs(e.parameters.value[0] / l1 - 1.0),
                                    std::abs(e.parameters.value[1] / l2 - 1.0)});
        }
        if (solved && !quiet && e.available) {
          // The drift between chained solves and k carried by it to the next period's middle.
          const double t_hand = t + 0.5 * o.period_s;
          for (int i = 0; i < 2; ++i) {
            const double lead = std::clamp(t_hand - e.center_t[i], 0.0, o.window_s);
            const double carried =
                e.parameters.value[i] + (e.rate_given[i] ? e.rate[i] * lead : 0.0);
            std::printf(
                "  k%d t_c %6.2f rate %+.5f (%.5f, z %.1f) carried %.4f err %+.2f %% (window %+.2f "
                "%%)\n",
                i + 1, e.center_t[i], e.rate[i], e.rate_sigma[i],
                e.rate_sigma[i] > 0 ? std::abs(e.rate[i]) / e.rate_sigma[i] : 0.0, carried,
                100.0 * (carried / plantLkx(sc, schedule, i, t_hand) - 1.0),
                100.0 * (e.parameters.value[i] / plantLkx(sc, schedule, i, t_hand) - 1.0));
          }
        }
        if (solved && !quiet) {
          const mhe::SlowStatistics& st = slow.statistics();
          std::printf(
              "t %6.2f span %5.1f k1 %.4f (%.4f, lkx %.3f) k2 %.4f (%.4f, lkx %.3f) b %+.3f (%.3f) "
              "rho %.4f c1 %.3f c2 %.3f mu %.3f it %ld %s nodes %d\n",
              t, e.span_s, e.parameters.value[0], e.sigma[0], l1, e.parameters.value[1], e.sigma[1],
              l2, e.parameters.value[2], e.sigma[2], e.parameters.value[3], e.parameters.value[4],
              e.parameters.value[5], log.truth[j].mu_max, st.iterations, st.last_status.c_str(),
              st.last_nodes);
        }
      }
      const mhe::SlowStatistics& st = slow.statistics();
      std::printf(
          "summary solves %ld failures %ld cov_failures %ld iterations %.2f per solve, "
          "cpu %.3f s = %.2f %% of real time, solve wall %.1f ms mean, eval share %.0f %%\n",
          st.solves, st.failures, st.covariance_failures,
          st.solves ? double(st.iterations) / st.solves : 0.0, cpu, 100.0 * cpu / sc.duration,
          st.solves ? 1e-3 * st.solve_us / st.solves : 0.0,
          st.solve_us > 0 ? 100.0 * st.eval_us / st.solve_us : 0.0);
      for (std::size_t i = 0; i < at.size(); ++i) {
        std::printf("at %.1f s: k1 %.4f (sd %.4f) err %+.2f %%, k2 %.4f (sd %.4f) err %+.2f %%\n",
                    at[i], k_at[2 * i], s_at[2 * i], 100.0 * (k_at[2 * i] / lkx_at[2 * i] - 1.0),
                    k_at[2 * i + 1], s_at[2 * i + 1],
                    100.0 * (k_at[2 * i + 1] / lkx_at[2 * i + 1] - 1.0));
      }
      std::printf("max |k/LKX-1| over the solves after %.1f s: %.2f %%\n", at.front(),
                  100.0 * max_err_after);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}

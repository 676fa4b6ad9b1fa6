/// @file simplified_mf_bias.cpp
/// Offline experiment: what fitting the estimators' simplified MF to the full MF over the
/// visited loads and slips (identification::fitSimplifiedMf) does to the low bias of mu_hat at
/// the end of the brake ramps (docs/identification.md, "Simplified MF: measured").
///
/// Fit on the training scenario (benchmarks/scenarios/paper_sawtooth.yaml, e = 0.8, noise-free
/// truth); each shipped estimator (ekf-paper, ekf, mhe; benchmarks/estimators/) is replayed with
/// its shipped simplified MF and with the fitted one (same_tyres: one fit over both wheels
/// starting from the rear tyre; own tyres: one fit per wheel), on the training scenario and on
/// held-out ones (the touring bike; e = 0.6), seeds 1-3. Printed: the mean and the range of
/// (mu_hat - mu_max) / mu_max at the end of every complete brake and drive ramp that ends at
/// least 6 s after the last friction change (the settled second half of each 12 s window).
///
///   experiment_simplified_mf_bias [--seeds N] [--estimators ekf-paper,ekf,mhe]
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/ekf/options.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/identification/simplified_fit.hpp"
#include "motomu/mhe/mhe.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace {

using namespace motomu;
namespace id = motomu::identification;

struct Variant {
  std::string estimator;  ///< shipped config name
  bool fitted = false;
};

std::unique_ptr<Estimator> build(const std::string& name, const EstimatorModel& model,
                                 const ConfigMap& options) {
  if (name == "ekf-paper")
    return std::make_unique<ekf::PaperEkf>(
        model, ekf::EkfOptions::fromConfig(options, ekf::EkfVariant::kSwitching));
  if (name == "ekf")
    return std::make_unique<ekf::JointEkf>(
        model, ekf::EkfOptions::fromConfig(options, ekf::EkfVariant::kJoint));
  return std::make_unique<mhe::MheEstimator>(model, mhe::MheOptions::fromConfig(options));
}

constexpr double kSettled = 6.0;  ///< s after a friction change

struct Bias {
  std::vector<double> brake, drive;
};

void addRampEnds(const SimulationResult& sim, const std::vector<double>& mu_hat, Bias* bias) {
  const auto& s = sim.log.samples;
  for (const SegmentResult& seg : sim.segments) {
    if (!seg.complete) continue;
    // Only ramps ending >= kSettled after the last friction change (the converged part of a
    // window; the known bias is a steady-state one).
    double last_change = 0.0;
    for (const FrictionChange& c : sim.friction_steps) {
      if (c.t <= seg.t_end && c.t > 0.0) last_change = c.t;
    }
    if (seg.t_end - last_change < kSettled) continue;
    std::size_t i = 0;
    while (i + 1 < s.size() && s[i].t < seg.t_end) ++i;
    const double truth = sim.log.truth[i].mu_max;
    (seg.kind == SegmentKind::kBrake ? bias->brake : bias->drive)
        .push_back((mu_hat[i] - truth) / truth);
  }
}

std::string stats(const std::vector<double>& v) {
  if (v.empty()) return "n/a";
  double mean = 0;
  for (double x : v) mean += x / v.size();
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  char buf[128];
  std::snprintf(buf, sizeof buf, "%+6.1f %% [%+6.1f, %+6.1f] (n=%zu)", 100 * mean, 100 * *lo,
                100 * *hi, v.size());
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 3;
  std::vector<std::string> estimators = {"ekf-paper", "ekf", "mhe"};
  for (int a = 1; a + 1 < argc; a += 2) {
    if (!std::strcmp(argv[a], "--seeds")) seeds = std::atoi(argv[a + 1]);
    if (!std::strcmp(argv[a], "--estimators")) {
      estimators.clear();
      std::stringstream s(argv[a + 1]);
      std::string e;
      while (std::getline(s, e, ',')) estimators.push_back(e);
    }
  }
  // Training: the visited loads and slips of paper_sawtooth at e = 0.8 (noise-free truth).
  const Scenario train =
      Scenario::fromYamlFile(dataPath("benchmarks/scenarios/paper_sawtooth.yaml"));
  const SimulationResult truth = simulateTruth(train);
  const id::SimplifiedFitSet front{"front", train.front_tyre, truth.mu_reference,
                                   id::visitedPoints(truth.log.truth, 1, 10)};
  const id::SimplifiedFitSet rear{"rear", train.rear_tyre, truth.mu_reference,
                                  id::visitedPoints(truth.log.truth, 2, 10)};

  struct Case {
    std::string label;
    Scenario scenario;
  };
  std::vector<Case> cases;
  cases.push_back({"train: paper_sawtooth e=0.8", train});
  Case touring{
      "held-out: touring bike e=0.8",
      Scenario::fromYamlFile(dataPath("benchmarks/scenarios/paper_sawtooth_touring.yaml"))};
  cases.push_back(touring);
  Case low{"held-out: paper_sawtooth e=0.6", train};
  low.scenario.setExcitation(0.6);
  cases.push_back(low);

  std::printf(
      "estimator | simplified MF | scenario | brake-ramp end bias mean [min, max] | "
      "drive-ramp end bias mean [min, max]\n");
  for (const std::string& name : estimators) {
    const std::string path = estimatorConfigPath(name);
    const YAML::Node root = loadYamlFile(path);
    const ConfigMap config(root, path);
    const EstimatorModel shipped = EstimatorModel::fromConfig(config.map("model"));
    const bool same =
        !root["model"] || !root["model"]["same_tyres"] || root["model"]["same_tyres"].as<bool>();
    EstimatorModel fitted = shipped;
    // Each wheel its own fitted simplified MF (for a same_tyres estimator: the option of
    // giving it two tyre models).
    EstimatorModel fitted_own = shipped;
    fitted_own.front =
        id::fitSimplifiedMf(SimplifiedMf::fromTyre(train.front_tyre), {front}).fitted;
    fitted_own.rear = id::fitSimplifiedMf(SimplifiedMf::fromTyre(train.rear_tyre), {rear}).fitted;
    if (same) {
      const id::SimplifiedFitResult r = id::fitSimplifiedMf(shipped.rear, {front, rear});
      fitted.rear = fitted.front = r.fitted;
      std::printf(
          "# %s fit (both wheels): rms |mu error| %.4f -> %.4f, max %.4f -> %.4f; c %.4f "
          "e_drive %.4f e_brake %.4f kx1 %.3f kx2 %.3f kx3 %.4f\n",
          name.c_str(), r.rms_before, r.rms_after, r.max_before, r.max_after, r.fitted.c,
          r.fitted.e_drive, r.fitted.e_brake, r.fitted.kx1, r.fitted.kx2, r.fitted.kx3);
    } else {
      const id::SimplifiedFitResult rf = id::fitSimplifiedMf(shipped.front, {front});
      const id::SimplifiedFitResult rr = id::fitSimplifiedMf(shipped.rear, {rear});
      fitted.front = rf.fitted;
      fitted.rear = rr.fitted;
      std::printf(
          "# %s fit front: rms %.4f -> %.4f (max %.4f -> %.4f); rear: rms %.4f -> %.4f "
          "(max %.4f -> %.4f)\n",
          name.c_str(), rf.rms_before, rf.rms_after, rf.max_before, rf.max_after, rr.rms_before,
          rr.rms_after, rr.max_before, rr.max_after);
    }
    for (const Case& c : cases) {
      const SimulationResult case_truth = simulateTruth(c.scenario);
      std::vector<std::pair<const char*, const EstimatorModel*>> models = {
          {"shipped", &shipped}, {same ? "fitted, one for both" : "fitted, own", &fitted}};
      if (same) models.push_back({"fitted, own", &fitted_own});
      for (const auto& [label, model] : models) {
        Bias bias;
        for (int seed = 1; seed <= seeds; ++seed) {
          const SimulationResult sim = resample(c.scenario, case_truth, seed);
          auto est = build(name, *model, config.map("options"));
          std::vector<double> mu_hat;
          mu_hat.reserve(sim.log.samples.size());
          for (const Sample& s : sim.log.samples) mu_hat.push_back(est->update(s).mu_max);
          addRampEnds(sim, mu_hat, &bias);
        }
        std::printf("%s | %s | %s | %s | %s\n", name.c_str(), label, c.label.c_str(),
                    stats(bias.brake).c_str(), stats(bias.drive).c_str());
        std::fflush(stdout);
      }
    }
  }
  return 0;
}

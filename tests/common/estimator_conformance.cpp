/// @file estimator_conformance.cpp
/// The conformance fixture's helpers (estimator_conformance.hpp), compiled once into
/// motomu_test_support; the tests themselves are in estimator_conformance_tests.cpp.
#include "estimator_conformance.hpp"

namespace motomu::conformance {

SimulationResult simulateSawtooth(double e, double duration,
                                  const std::vector<FrictionStep>& friction, std::uint64_t seed) {
  Scenario s = Scenario::defaults();
  s.duration = duration;
  s.friction = friction;
  s.seed = seed;
  s.setExcitation(e);
  s.validate();
  return simulate(s);
}

std::vector<size_t> corruptSamples(std::vector<Sample>* samples) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::mt19937 rng(12345);
  std::vector<Sample>& s = *samples;
  std::vector<size_t> spikes;
  auto field = [](Sample& x, int c) -> double& {
    switch (c) {
      case 0:
        return x.ax;
      case 1:
        return x.omega1;
      case 2:
        return x.omega2;
      case 3:
        return x.T1;
      default:
        return x.T2;
    }
  };
  const size_t n = s.size();
  // Random single-channel NaN (0.5 % of the values).
  std::uniform_int_distribution<size_t> pick(10, n - 10);
  for (size_t i = 0; i < n / 200; ++i) field(s[pick(rng)], static_cast<int>(i % 5)) = kNaN;
  // Dropouts: every channel NaN for 50 samples, three times; one channel for 300 samples.
  for (size_t start : {n / 7, n / 3, (2 * n) / 3}) {
    for (size_t k = start; k < start + 50 && k < n; ++k) {
      for (int c = 0; c < 5; ++c) field(s[k], c) = kNaN;
    }
  }
  for (size_t k = n / 2; k < n / 2 + 300 && k < n; ++k) s[k].omega1 = kNaN;
  // Spikes in the measurements: +-Inf and +-1e9, isolated.
  const double values[] = {kInf, -kInf, 1e9, -1e9};
  for (size_t i = 0; i < 40; ++i) {
    const size_t k = pick(rng);
    field(s[k], static_cast<int>(i % 3)) = values[i % 4];
    spikes.push_back(k);
  }
  // Torque spikes.
  for (size_t i = 0; i < 8; ++i) field(s[pick(rng)], 3 + static_cast<int>(i % 2)) = values[i % 4];
  // A repeated time stamp, a NaN time and a 0.2 s gap (samples removed).
  s[n / 5].t = s[n / 5 - 1].t;
  s[n / 4].t = kNaN;
  s.erase(s.begin() + static_cast<long>((3 * n) / 4),
          s.begin() + static_cast<long>((3 * n) / 4 + 200));
  // The erase shifted later spike indices; keep only those before it.
  std::vector<size_t> kept;
  for (size_t k : spikes) {
    if (k < (3 * n) / 4) kept.push_back(k);
  }
  return kept;
}

ConfigMap EstimatorConformance::configWith(const std::string& key, const std::string& value) const {
  YAML::Node root = loadYamlFile(GetParam().config_file);
  if (!key.empty()) {
    YAML::Node node = root;
    for (const std::string& k : GetParam().options_path) node.reset(node[k]);
    node[key] = YAML::Load(value);
  }
  return ConfigMap(root, GetParam().config_file);
}

std::vector<Estimate> EstimatorConformance::run(Estimator& est,
                                                const std::vector<Sample>& samples) {
  std::vector<Estimate> out;
  out.reserve(samples.size());
  for (const Sample& s : samples) out.push_back(est.update(s));
  return out;
}

void EstimatorConformance::expectSane(const std::vector<Sample>& samples,
                                      const std::vector<Estimate>& est) const {
  const ConformanceCase& c = GetParam();
  ASSERT_EQ(samples.size(), est.size());
  int bad = 0;
  for (size_t k = 0; k < est.size() && bad < 5; ++k) {
    const Estimate& e = est[k];
    const bool finite = std::isfinite(e.mu_max) && std::isfinite(e.mu_sigma) &&
                        std::isfinite(e.vx) && std::isfinite(e.omega1) && std::isfinite(e.omega2) &&
                        std::isfinite(e.update_us) && std::isfinite(e.t);
    const bool in_bounds = e.mu_max >= c.mu_lo - 1e-12 && e.mu_max <= c.mu_hi + 1e-12;
    const bool sigma_ok = e.mu_sigma >= 0.0 && e.update_us >= 0.0;
    const bool t_ok = !std::isfinite(samples[k].t) || e.t == samples[k].t;
    if (!(finite && in_bounds && sigma_ok && t_ok)) {
      ++bad;
      ADD_FAILURE() << "sample " << k << " (t = " << samples[k].t << "): mu " << e.mu_max
                    << " sigma " << e.mu_sigma << " vx " << e.vx << " omega " << e.omega1 << "/"
                    << e.omega2 << " t " << e.t << " update_us " << e.update_us << " status "
                    << toString(e.status);
    }
  }
}

void EstimatorConformance::expectInsideAtWindowEnds(const SimulationResult& sim,
                                                    const std::vector<Estimate>& est,
                                                    const std::string& what) const {
  const auto& truth = sim.log.truth;
  ASSERT_TRUE(sim.log.hasTruth());
  for (size_t k = 1; k <= truth.size(); ++k) {
    if (k < truth.size() && truth[k].mu_max == truth[k - 1].mu_max) continue;
    const double mu = truth[k - 1].mu_max;
    EXPECT_NEAR(est[k - 1].mu_max, mu, GetParam().band * mu)
        << what << ": window ending at t = " << sim.log.samples[k - 1].t;
  }
}

}  // namespace motomu::conformance

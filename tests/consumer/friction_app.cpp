/// @file friction_app.cpp
/// Builds the shipped `ekf` and `mhe` estimator configs through an installed motomu's registry
/// (motomu::estimators, no harness) and runs a steady ride through them. Prints the data root it used and one line per estimator; exits 1
/// on a wrong answer.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "motomu/core/data_dir.hpp"
#include "motomu/ekf/friction_ekf.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/mhe/mhe.hpp"

// The estimator headers reach neither the parsers nor the solvers.
#if defined(YAML_CPP_API) || defined(FMT_VERSION) || defined(__IPTNLP_HPP__) || \
    defined(NLOPT_HPP) || defined(FFTW3_H) || defined(SNDFILE_H)
#error "a motomu estimator header includes a parser or solver header"
#endif

int main() {
  std::printf("data %s\n", motomu::dataDir().c_str());
  std::printf("package data %s\n", PACKAGE_DATA_DIR);
  const motomu::EstimatorRegistry& registry = motomu::estimatorRegistry();
  int failures = 0;
  for (const char* name : {"ekf", "mhe"}) {
    const std::string file =
        motomu::dataPath(std::string("benchmarks/estimators/") + name + ".yaml");
    std::unique_ptr<motomu::Estimator> estimator = registry.buildFromFile(file);
    // Steady 20 m/s, free rolling: the estimate stays finite and near its prior.
    const double vx = 20.0, radius = 0.3;
    motomu::Estimate e;
    for (int k = 0; k < 50; ++k) {
      motomu::Sample s;
      s.t = 0.01 * k;
      s.omega1 = s.omega2 = vx / radius;
      e = estimator->update(s);
    }
    const bool ok = std::string(estimator->name()) == name && std::isfinite(e.mu_max) &&
                    e.mu_max > 0.0 && e.mu_max < 2.0 && std::isfinite(e.mu_sigma) &&
                    e.mu_sigma > 0.0 && std::abs(e.vx - vx) < 2.0;
    std::printf("%s mu_max %.4f sigma %.4f vx %.3f status %s %s\n", name, e.mu_max, e.mu_sigma,
                e.vx, motomu::toString(e.status), ok ? "ok" : "WRONG");
    failures += ok ? 0 : 1;
  }
  return failures == 0 ? 0 : 1;
}

/// @file fuzz_yaml_config.cpp
/// The strict YAML config readers on arbitrary text: the input is read as a scenario
/// (Scenario::fromYamlFile), as an estimator config (registry build, as `estimate --config`),
/// as a bike and as a suite (Suite::fromFile, validateEstimators and the load-time checks of
/// SuiteRunner). Only motomu::InputError may leave them.
#include <cstdint>
#include <cstdlib>

#include "fuzz_support.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/suite.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace {
template <class F>
void onlyInputErrors(F&& f) {
  try {
    f();
  } catch (const motomu::InputError&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = motomu::fuzz::writeInput(data, size, "fuzz_config.yaml");
  onlyInputErrors([&] { motomu::Scenario::fromYamlFile(path); });
  onlyInputErrors([&] { motomu::BikeParameters::fromYamlFile(path); });
  onlyInputErrors([&] {
    motomu::estimatorRegistry().build(motomu::ConfigMap(motomu::loadYamlFile(path), path));
  });
  onlyInputErrors([&] {
    const motomu::harness::Suite suite = motomu::harness::Suite::fromFile(path);
    suite.validateEstimators();
    motomu::harness::SuiteRunner runner(suite);
  });
  return 0;
}

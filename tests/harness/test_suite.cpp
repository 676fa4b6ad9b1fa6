/// @file test_suite.cpp
/// Suite files: defaults, grid rules, the shipped suites, and bad files with their messages.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/suite.hpp"

namespace motomu::harness {
namespace {

const std::string kBroken = std::string(MOTOMU_TEST_DATA_DIR) + "/suites_broken/";

/// The message of the InputError that loading `file` throws ("" if it does not throw).
std::string errorOf(const std::string& file) {
  try {
    Suite::fromFile(kBroken + file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Suite, DefaultGridAndQuickProfile) {
  const std::vector<double> g = Suite::defaultSweep();
  ASSERT_EQ(g.size(), 14u);
  EXPECT_DOUBLE_EQ(g.front(), 0.30);
  EXPECT_DOUBLE_EQ(g[6], 0.60);  // exact decimal values, no accumulated rounding
  EXPECT_DOUBLE_EQ(g[10], 0.80);
  EXPECT_DOUBLE_EQ(g.back(), 0.95);
  Suite s;
  s.sweep = g;
  EXPECT_EQ(s.referenceIndex(), 10);  // 0.8 lies on the grid: reused, not rerun
  EXPECT_EQ(s.excitations().size(), 14u);
  s.applyQuick();
  EXPECT_EQ(s.seeds, 2);
  EXPECT_EQ(s.sweep, (std::vector<double>{0.4, 0.6, 0.8}));
  s.reference_excitation = 0.75;  // off the grid: appended, not part of the sweep
  ASSERT_EQ(s.excitations().size(), 4u);
  EXPECT_EQ(s.referenceIndex(), 3);
  EXPECT_FALSE(s.onGrid(3));
  EXPECT_TRUE(s.onGrid(2));
}

TEST(Suite, ShippedPaperSuite) {
  const Suite s = Suite::fromFile(std::string(MOTOMU_DATA_DIR) + "/benchmarks/suites/paper.yaml");
  EXPECT_EQ(s.name, "paper");
  ASSERT_EQ(s.estimators.size(), 3u);
  EXPECT_EQ(s.estimators[0].name, "ekf-paper");
  EXPECT_EQ(s.estimators[1].name, "ekf");
  EXPECT_EQ(s.estimators[2].name, "mhe");
  EXPECT_EQ(s.estimators[2].type, "mhe");
  EXPECT_DOUBLE_EQ(s.estimators[2].config["options"]["budget_ms"].as<double>(), 0.0);
  EXPECT_EQ(s.seeds, 20);
  EXPECT_EQ(s.sweep, Suite::defaultSweep());
  EXPECT_DOUBLE_EQ(s.reference_excitation, 0.8);
  EXPECT_DOUBLE_EQ(s.metrics.band, 0.10);
  ASSERT_EQ(s.scenarios.size(), 1u);
  EXPECT_NE(s.scenarios[0].find("paper_sawtooth.yaml"), std::string::npos);
  EXPECT_EQ(s.estimator_bike, EstimatorBike::kScenario);  // the default
  s.validateEstimators();
  // The tuning suite tunes every estimator with the scenario's bike.
  const Suite tuning =
      Suite::fromFile(std::string(MOTOMU_DATA_DIR) + "/benchmarks/suites/tuning.yaml");
  EXPECT_EQ(tuning.estimator_bike, EstimatorBike::kScenario);
}

TEST(Suite, EveryShippedSuiteAndEstimatorConfigLoads) {
  namespace fs = std::filesystem;
  const fs::path root(MOTOMU_DATA_DIR);
  int suites = 0, configs = 0;
  for (const auto& e : fs::directory_iterator(root / "benchmarks/suites")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    const Suite s = Suite::fromFile(e.path().string());
    EXPECT_NO_THROW(s.validateEstimators());
    ++suites;
  }
  for (const auto& e : fs::directory_iterator(root / "benchmarks/estimators")) {
    if (e.path().extension() != ".yaml") continue;
    SCOPED_TRACE(e.path().string());
    EXPECT_NO_THROW(estimatorRegistry().buildFromFile(e.path().string()));
    ++configs;
  }
  EXPECT_GE(suites, 10);
  EXPECT_GE(configs, 9);
}

TEST(Suite, OverrideWithNullRemovesAShippedKey) {
  // ekf.yaml names simplified_mf options, which a fitted file replaces: null removes them.
  const std::filesystem::path path =
      std::filesystem::path(testing::TempDir()) / "override_null_suite.yaml";
  const std::string fitted = "../../data/tyres/simplified_sport_tourer.yaml";
  std::ofstream(path)
      << "name: fitted\nscenarios: [a.yaml]\nestimators:\n"
         "  - {use: ekf, name: ekf-fitted, model: {simplified_mf: null, same_tyres: null, "
         "simplified_mf_file: "
      << fitted << "}}\n";
  const Suite s = Suite::fromFile(path.string());
  EXPECT_FALSE(s.estimators[0].config["model"]["simplified_mf"].IsDefined());
  EXPECT_NO_THROW(s.validateEstimators());
  // Without the null the shipped key stays and contradicts the fitted file.
  std::ofstream(path) << "name: fitted\nscenarios: [a.yaml]\nestimators:\n"
                         "  - {use: ekf, name: ekf-fitted, model: {simplified_mf_file: "
                      << fitted << "}}\n";
  try {
    Suite::fromFile(path.string()).validateEstimators();
    ADD_FAILURE() << "simplified_mf beside simplified_mf_file accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("simplified_mf"), std::string::npos) << e.what();
  }
}

TEST(Suite, AWrappersOverridesGoToItsInlineInnerEstimator) {
  const std::filesystem::path path =
      std::filesystem::path(testing::TempDir()) / "wrapper_override_suite.yaml";
  std::ofstream(path) << "name: wrapped\nscenarios: [a.yaml]\nestimators:\n"
                         "  - {use: mhe-production, name: mp, options: {budget_ms: 0}, "
                         "alignment: {wheel_speed_age: 0.008}}\n";
  const Suite s = Suite::fromFile(path.string());
  const YAML::Node c = s.estimators[0].config;
  EXPECT_EQ(c["inner"]["options"]["budget_ms"].as<double>(), 0.0);
  EXPECT_EQ(c["inner"]["options"]["rate"].as<double>(), 25.0);  // the shipped options kept
  EXPECT_FALSE(c["options"].IsDefined());
  EXPECT_EQ(c["alignment"]["wheel_speed_age"].as<double>(), 0.008);
  EXPECT_EQ(c["alignment"]["torque_lag"]["T2"].as<double>(), 0.03);
  EXPECT_NO_THROW(s.validateEstimators());
}

TEST(Suite, EstimatorBikeKeyKeepsTheConfigsBike) {
  const std::filesystem::path path =
      std::filesystem::path(testing::TempDir()) / "estimator_bike_suite.yaml";
  std::ofstream(path) << "name: own-bike\n"
                         "scenarios: [a.yaml]\n"
                         "estimators: [ekf]\n"
                         "estimator_bike: estimator\n";
  EXPECT_EQ(Suite::fromFile(path.string()).estimator_bike, EstimatorBike::kEstimator);
}

TEST(Suite, InlineEstimatorsAndRangeSweep) {
  const std::string dir = std::filesystem::path(testing::TempDir()).lexically_normal().string();
  const std::string path = (std::filesystem::path(dir) / "inline_suite.yaml").string();
  std::ofstream(path) << "name: two-ekfs\n"
                         "scenarios: [a.yaml, /abs/b.yaml]\n"
                         "estimators:\n"
                         "  - {type: ekf, name: ekf-a}\n"
                         "  - {type: ekf, name: ekf-b, options: {}}\n"
                         "sweep: {from: 0.5, to: 0.7, step: 0.1}\n"
                         "seeds: 3\n"
                         "base_seed: 100\n"
                         "band: 0.05\n";
  const Suite s = Suite::fromFile(path);
  ASSERT_EQ(s.estimators.size(), 2u);
  EXPECT_EQ(s.estimators[0].type, "ekf");
  EXPECT_EQ(s.estimators[1].name, "ekf-b");
  EXPECT_EQ(s.sweep, (std::vector<double>{0.5, 0.6, 0.7}));
  EXPECT_EQ(s.referenceIndex(), 3);  // 0.8 not on this grid
  EXPECT_EQ(*s.base_seed, 100);
  EXPECT_DOUBLE_EQ(s.metrics.band, 0.05);
  EXPECT_EQ(s.scenarios[0], (std::filesystem::path(dir) / "a.yaml").string());  // relative
  EXPECT_EQ(s.scenarios[1], "/abs/b.yaml");
}

TEST(Suite, BadFilesNameFileLineAndKey) {
  EXPECT_EQ(errorOf("unknown_key.yaml")
                .rfind(kBroken + "unknown_key.yaml:5: key 'sweeps': "
                                 "unknown key",
                       0),
            0u)
      << errorOf("unknown_key.yaml");
  EXPECT_EQ(errorOf("bad_band.yaml"),
            kBroken + "bad_band.yaml:5: key 'band': value 1.5 out of range [0.0001, 0.99]");
  EXPECT_EQ(errorOf("duplicate_names.yaml"),
            kBroken +
                "duplicate_names.yaml:5: key 'estimators[1]': duplicate estimator name "
                "'same' (give each entry a unique 'name:')");
  EXPECT_EQ(errorOf("sweep_reversed.yaml"),
            kBroken + "sweep_reversed.yaml:7: key 'sweep.to': must not be below 'from'");
  EXPECT_EQ(errorOf("sweep_not_a_number.yaml"),
            kBroken +
                "sweep_not_a_number.yaml:5: key 'sweep[1]': expected a finite number, "
                "got 'high'");
  EXPECT_NE(errorOf("sweep_duplicate.yaml").find("key 'sweep': duplicate excitation value 0.4"),
            std::string::npos)
      << errorOf("sweep_duplicate.yaml");
  EXPECT_EQ(errorOf("missing_scenarios.yaml"),
            kBroken +
                "missing_scenarios.yaml:1: key 'scenarios': required: a scenario file or "
                "a list of them");
  EXPECT_NE(errorOf("unknown_estimator.yaml").find("no estimator named 'no-such-estimator'"),
            std::string::npos);
  // The suite's file, line and key, not the shipped directory's name for it.
  EXPECT_EQ(errorOf("unknown_estimator.yaml").rfind(kBroken + "unknown_estimator.yaml:", 0), 0u)
      << errorOf("unknown_estimator.yaml");
  EXPECT_NE(errorOf("use_path.yaml")
                .find("use_path.yaml:5: key 'estimators[0].use': expected the name of a shipped "
                      "estimator config"),
            std::string::npos)
      << errorOf("use_path.yaml");
  EXPECT_EQ(errorOf("seeds_fraction.yaml"),
            kBroken + "seeds_fraction.yaml:5: key 'seeds': expected an integer, got '2.5'");
  EXPECT_EQ(errorOf("estimator_typo.yaml")
                .rfind(kBroken + "estimator_typo.yaml:5: key 'estimators[0].nmae': unknown key", 0),
            0u)
      << errorOf("estimator_typo.yaml");
  EXPECT_EQ(errorOf("estimator_no_type.yaml"),
            kBroken +
                "estimator_no_type.yaml:4: key 'estimators[0].type': required string is "
                "missing");
  EXPECT_EQ(errorOf("empty_estimators.yaml"),
            kBroken +
                "empty_estimators.yaml:3: key 'estimators': expected a non-empty list of "
                "estimator names or inline configs");
  EXPECT_NE(errorOf("no_such_file.yaml").find("cannot open file"), std::string::npos);
  EXPECT_EQ(errorOf("bad_estimator_bike.yaml")
                .rfind(kBroken + "bad_estimator_bike.yaml:5: key 'estimator_bike': ", 0),
            0u)
      << errorOf("bad_estimator_bike.yaml");
  EXPECT_NE(errorOf("bad_estimator_bike.yaml").find("scenario"), std::string::npos);
}

TEST(Suite, BadEstimatorOptionsFailBeforeAnyCase) {
  const std::string path = testing::TempDir() + "/bad_options.yaml";
  std::ofstream(path) << "name: bad\n"
                         "scenarios: a.yaml\n"
                         "estimators:\n"
                         "  - {type: ekf, name: e, options: {no_such_option: 1}}\n";
  const Suite s = Suite::fromFile(path);
  try {
    s.validateEstimators();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_option"), std::string::npos) << e.what();
    EXPECT_EQ(e.file(), path);
  }
}

}  // namespace
}  // namespace motomu::harness

namespace motomu::harness {
namespace {

TEST(Suite, FileNamesTheSystemRefusesAreInputErrors) {
  // Names longer than NAME_MAX make std::filesystem's throwing queries raise filesystem_error;
  // every estimator-config reader reports them as a file it cannot find, naming the key.
  const std::string name(300, 'n');
  const struct {
    std::string yaml, key;
  } cases[] = {
      {"{type: fused, name: f, inner: " + name + ".yaml}", "inner"},
      {"{type: fused, name: f, inner: {use: " + name + "}}", "use"},
      {"{type: fused, name: f, inner: mhe, fusion: {classifier: " + name + ".yaml}}", "classifier"},
      {"{type: ekf, name: e, model: {simplified_mf_file: " + name + "}}", "simplified_mf_file"},
      {"{type: ekf, name: e, model: {bike: " + name + ".yaml}}", name},
  };
  for (const auto& c : cases) {
    try {
      estimatorRegistry().build(ConfigMap(YAML::Load(c.yaml), "<test>"));
      ADD_FAILURE() << "accepted: " << c.yaml.substr(0, 60);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.key), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(estimatorConfigPath(name), InputError);
}

TEST(Suite, ShippedConfigWithOverrides) {
  const std::string path = testing::TempDir() + "/use_suite.yaml";
  std::ofstream(path) << "name: overrides\n"
                         "scenarios: a.yaml\n"
                         "estimators:\n"
                         "  - ekf\n"
                         "  - use: ekf\n"
                         "    name: ekf-slow\n"
                         "    options: {q_mu: 0.001}\n";
  const Suite s = Suite::fromFile(path);
  ASSERT_EQ(s.estimators.size(), 2u);
  const EstimatorSpec& e = s.estimators[1];
  EXPECT_EQ(e.name, "ekf-slow");
  EXPECT_EQ(e.type, "ekf");
  EXPECT_EQ(e.file, std::string(MOTOMU_DATA_DIR) + "/benchmarks/estimators/ekf.yaml");
  EXPECT_DOUBLE_EQ(e.config["options"]["q_mu"].as<double>(), 0.001);
  // Every other option of the shipped file is kept.
  const YAML::Node shipped = YAML::LoadFile(e.file);
  for (auto it = shipped["options"].begin(); it != shipped["options"].end(); ++it) {
    const std::string k = it->first.Scalar();
    if (k != "q_mu") {
      EXPECT_TRUE(e.config["options"][k].IsDefined()) << k;
    }
  }
  EXPECT_EQ(e.config["name"].as<std::string>(), "ekf-slow");
  EXPECT_FALSE(s.estimators[0].config["options"]["q_mu"].as<double>() == 0.001);
  s.validateEstimators();
}

TEST(Suite, BadOverridesNameTheSuiteEntry) {
  const std::string path = testing::TempDir() + "/use_bad.yaml";
  std::ofstream(path) << "name: overrides\n"
                         "scenarios: a.yaml\n"
                         "estimators:\n"
                         "  - use: ekf\n"
                         "    options: {no_such_option: 1}\n";
  const Suite s = Suite::fromFile(path);
  try {
    s.validateEstimators();
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.key(), "estimators[0]");
    EXPECT_NE(std::string(e.what()).find("no_such_option"), std::string::npos) << e.what();
  }
  const std::string path2 = testing::TempDir() + "/use_bad2.yaml";
  std::ofstream(path2) << "name: overrides\n"
                          "scenarios: a.yaml\n"
                          "estimators:\n"
                          "  - {use: ekf, optoins: {}}\n";
  try {
    Suite::fromFile(path2);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "estimators[0].optoins");
  }
}

}  // namespace
}  // namespace motomu::harness

/// @file test_fit_cli.cpp
/// `motomu fit` end to end: FITTED.tir and FIT.json, bad input exits 2 naming file, line, key.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_runner.hpp"
#include "motomu/core/config.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/identification/fit_data.hpp"
#include "motomu/tyre/tyre.hpp"
#include "synthetic.hpp"

namespace motomu {
namespace {

using test_support::runCli;

struct Files {
  std::filesystem::path dir;
  std::string points, out, report;
};

Files writePoints(const std::string& name, const std::string& body) {
  Files f;
  f.dir = test_support::tempDir("fit_cli_" + name);
  f.points = (f.dir / "points.csv").string();
  f.out = (f.dir / "FITTED.tir").string();
  f.report = (f.dir / "FIT.json").string();
  std::ofstream(f.points) << body;
  return f;
}

std::string syntheticCsv() {
  MfTyre t = MfTyre::fromFile(test_support::rearTyrePath());
  t.lmux = 0.55;
  t.lkx = 1.2;
  const identification::FitData d = test_support::syntheticFrictionData(
      t, {900, 1600, 2300}, test_support::slipGrid(-0.25, 0.25, 26), 0.01, 5);
  std::string s = "# synthetic test points\nFz,kappa,Fx\n";
  char buf[128];
  for (const auto& p : d.points) {
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g\n", p.fz, p.kappa, p.value * p.fz);
    s += buf;
  }
  return s;
}

std::string fitArgs(const Files& f, const std::string& params) {
  return "fit --tir '" + test_support::rearTyrePath() + "' --data '" + f.points + "' --params " +
         params + " --out '" + f.out + "' --report '" + f.report + "'";
}

TEST(FitCli, WritesFittedTirAndReport) {
  const Files f = writePoints("ok", syntheticCsv());
  const auto r = runCli(fitArgs(f, "LMUX,LKX") + " --loss huber");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(r.out.find("LMUX"), std::string::npos) << r.out;
  const MfTyre back = MfTyre::fromFile(f.out);
  EXPECT_NEAR(back.lmux, 0.55, 0.01);
  EXPECT_NEAR(back.lkx, 1.2, 0.06);
  const std::string json = test_support::readTextFile(f.report);
  for (const char* key :
       {"\"params\"", "\"LMUX\"", "\"value\"", "\"ci95\"", "\"correlation\"", "\"rmse\"",
        "\"points\": 78", "\"algorithm\"", "\"status\"", "\"loss\": \"huber\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << "\n" << json;
  }
  EXPECT_LT(json.find("\"LMUX\""), json.find("\"LKX\""));  // the --params order
  const std::string tir = test_support::readTextFile(f.out);
  EXPECT_EQ(tir.rfind("$ motomu fit: LMUX, LKX fitted to", 0), 0u) << tir.substr(0, 200);
}

TEST(FitCli, GlobalStage) {
  const Files f = writePoints("global", syntheticCsv());
  const auto r = runCli(fitArgs(f, "LMUX,LKX,PCX1") + " --global --global-algorithm mlsl");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  EXPECT_NE(test_support::readTextFile(f.report).find("G_MLSL_LDS"), std::string::npos);
}

void expectBadInput(const std::string& args, const std::string& points_body,
                    std::initializer_list<const char*> expected, const std::string& name) {
  const Files f = writePoints(name, points_body);
  const auto r = runCli(fitArgs(f, args));
  EXPECT_EQ(r.exit_code, 2) << r.all();
  for (const char* e : expected) {
    std::string want = e;
    if (want == "@points") want = f.points;
    EXPECT_NE(r.err.find(want), std::string::npos) << "want '" << want << "' in: " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(f.out)) << "no FITTED.tir after an error";
}

TEST(FitCli, BadInputExitsTwoNamingFileLineAndKey) {
  const std::string good = syntheticCsv();
  expectBadInput("LMUX", good + "1600,nan,100\n", {"@points", ":81", "key 'kappa'"}, "nan");
  expectBadInput("LMUX", "# header only\nFz,kappa,mu\n", {"@points", "no data points"}, "empty");
  expectBadInput("LMUX,LQX", good, {"command line", "key '--params LQX'", "unknown parameter"},
                 "unknown");
  expectBadInput("LMUX --bound LMUX=1.5:0.2", good, {"key '--bound LMUX'", "contradictory bounds"},
                 "bounds");
  expectBadInput("LMUX,LKX,LMUX", good, {"key '--params LMUX'", "listed twice"}, "duplicate");
  expectBadInput("LMUX --bound LKX=0.5:2", good, {"key '--bound LKX'", "not fitted"}, "unfitted");
  expectBadInput("LMUX,PDX2",
                 "Fz,kappa,mu\n1600,0.05,0.6\n1600,0.1,0.62\n1600,0.15,0.6\n"
                 "1600,0.2,0.58\n1600,-0.1,-0.6\n1600,-0.2,-0.6\n",
                 {"@points", "key 'PDX2'", "not identifiable", "load-dependent"}, "one_load");
  expectBadInput("LMUX --loss cubic", good, {"key '--loss'"}, "loss");
  expectBadInput("LMUX --bound LMUX=0.2", good, {"key '--bound'", "NAME=LOWER:UPPER"}, "syntax");
}

TEST(FitCli, SimplifiedWritesYamlAndReducesTheMismatch) {
  const auto dir = test_support::testDir();
  const std::string scenario = (dir / "short.yaml").string(), out = (dir / "s.yaml").string();
  std::ofstream(scenario) << "name: short\nduration: 12.0\nmanoeuvre: {type: sawtooth, "
                             "excitation: 0.8, segment: 2.0}\nfriction:\n  - {t: 0.0, lambda_mux: "
                             "1.0}\n  - {t: 6.0, lambda_mux: 0.6}\n";
  const auto r =
      runCli("fit --simplified --scenario '" + scenario + "' --tyres own --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.all();
  const std::string yaml = test_support::readTextFile(out);
  for (const char* key : {"same_tyres: false", "front:", "rear:", "  e_brake: ", "  kx3: ",
                          "  c: 1.606", "# front: ", "#   e_drive kept at the start value"}) {
    EXPECT_NE(yaml.find(key), std::string::npos) << key << "\n" << yaml;
  }
  double before = 0, after = 0;
  const size_t at = yaml.find("# front: ");
  ASSERT_EQ(std::sscanf(yaml.c_str() + at, "# front: %*d points, |mu error| rms %lf -> %lf",
                        &before, &after),
            2)
      << yaml;
  EXPECT_LT(after, 0.5 * before);

  // An estimator model reads the file back exactly (model key simplified_mf_file).
  const std::string config = (dir / "model.yaml").string();
  std::ofstream(config) << "simplified_mf_file: s.yaml\n";
  const EstimatorModel fitted = EstimatorModel::fromConfig(ConfigMap(loadYamlFile(config), config));
  double front_c = 0, rear_e_brake = 0;
  ASSERT_EQ(std::sscanf(yaml.c_str() + yaml.find("\nfront:\n"),
                        "\nfront:\n  stiffness_law: full\n  c: %lf", &front_c),
            1);
  const size_t rear_at = yaml.find("e_brake: ", yaml.find("\nrear:\n"));
  ASSERT_EQ(std::sscanf(yaml.c_str() + rear_at, "e_brake: %lf", &rear_e_brake), 1);
  EXPECT_EQ(fitted.front.c, front_c);
  EXPECT_EQ(fitted.rear.e_brake, rear_e_brake);
  const EstimatorModel rule =
      EstimatorModel::fromConfig(ConfigMap(YAML::Load("{same_tyres: false}"), "<rule>"));
  EXPECT_NE(fitted.front.fx(1500.0, -0.08, 1.0), rule.front.fx(1500.0, -0.08, 1.0));
  // same_tyres may repeat the file's; a contradicting one, or tyre keys beside it, are errors;
  // a bad coefficient names the fitted file and the key.
  std::ofstream(config) << "simplified_mf_file: s.yaml\nsame_tyres: false\n";
  EXPECT_EQ(EstimatorModel::fromConfig(ConfigMap(loadYamlFile(config), config)).front.c, front_c);
  std::ofstream(config) << "simplified_mf_file: s.yaml\nsame_tyres: true\n";
  try {
    EstimatorModel::fromConfig(ConfigMap(loadYamlFile(config), config));
    ADD_FAILURE() << "same_tyres beside simplified_mf_file accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("same_tyres"), std::string::npos) << e.what();
  }
  std::string broken = yaml;
  broken.replace(broken.find("  c: ", broken.find("\nrear:\n")), 5, "  c: 2.5 #");
  std::ofstream((dir / "broken.yaml").string()) << broken;
  std::ofstream(config) << "simplified_mf_file: broken.yaml\n";
  try {
    EstimatorModel::fromConfig(ConfigMap(loadYamlFile(config), config));
    ADD_FAILURE() << "C = 2.5 accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("broken.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("rear.c"), std::string::npos) << what;
  }

  const auto bad =
      runCli("fit --simplified --scenario '" + scenario + "' --tyres both --out '" + out + "'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("--tyres"), std::string::npos) << bad.err;

  // --params: only E fitted, the slip stiffness stays the .tir's (PKX1 of the rear tyre).
  const std::string anchored = (dir / "anchored.yaml").string();
  const auto a = runCli("fit --simplified --scenario '" + scenario +
                        "' --tyres own --params e_drive,e_brake --out '" + anchored + "'");
  ASSERT_EQ(a.exit_code, 0) << a.all();
  const std::string ayaml = test_support::readTextFile(anchored);
  double kx1 = 0;
  ASSERT_EQ(
      std::sscanf(ayaml.c_str() + ayaml.find("kx1: ", ayaml.find("\nrear:\n")), "kx1: %lf", &kx1),
      1)
      << ayaml;
  EXPECT_DOUBLE_EQ(kx1, 25.939);
  EXPECT_NE(ayaml.find("--params e_drive,e_brake"), std::string::npos) << ayaml;
  const auto unknown = runCli("fit --simplified --scenario '" + scenario +
                              "' --params e_drive,LMUX --out '" + anchored + "'");
  EXPECT_EQ(unknown.exit_code, 2);
  EXPECT_NE(unknown.err.find("--params"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("LMUX"), std::string::npos) << unknown.err;
}

TEST(FitCli, MissingOptions) {
  const auto r = runCli("fit --tir '" + test_support::rearTyrePath() + "' --params LMUX");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--data"), std::string::npos) << r.err;
  const auto s = runCli("fit --simplified --out x.yaml");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("--scenario"), std::string::npos) << s.err;
}

}  // namespace
}  // namespace motomu

namespace motomu {
namespace {

TEST(FitCli, GlobalEndsInTheBetterFitAndIntervalsStayInTheBounds) {
  const std::string tir = std::string(MOTOMU_DATA_DIR) + "/data/tyres/rear_180_55_ZR17.tir";
  const std::string data = std::string(MOTOMU_DATA_DIR) + "/data/road_tests/wet_concrete.csv";
  const auto dir = test_support::testDir();
  auto rmseOf = [&](const std::string& extra, const std::string& name) {
    const std::string report = (dir / (name + ".json")).string();
    const auto r =
        runCli("fit --tir '" + tir + "' --data '" + data + "' --params LMUX,LKX,PDX2,PEX1 --out '" +
               (dir / (name + ".tir")).string() + "' --report '" + report + "'" + extra);
    EXPECT_EQ(r.exit_code, 0) << r.all();
    const nlohmann::json j = nlohmann::json::parse(test_support::readTextFile(report));
    for (const auto& [p, v] : j["params"].items()) {
      const double lo = v["bounds"][0], hi = v["bounds"][1];
      EXPECT_GE(v["ci95"][0].get<double>(), lo) << name << " " << p;
      EXPECT_LE(v["ci95"][1].get<double>(), hi) << name << " " << p;
    }
    return j["rmse"].get<double>();
  };
  const double local = rmseOf("", "local");
  // The global stage alone ended at RMSE 0.091 with PEX1 at its bound; the result is never
  // worse than the local fit.
  EXPECT_LE(rmseOf(" --global", "global"), local * (1 + 1e-6));
  EXPECT_LT(local, 0.02);
  // A bound the optimum presses against: at the bound, the interval one-sided.
  rmseOf(" --bound PEX1=-10:0.02", "bounded");
}

TEST(FitCli, SimplifiedStrideLeavingTooFewPointsIsRefused) {
  const auto dir = test_support::testDir();
  const std::string scenario = (dir / "short.yaml").string(), out = (dir / "s.yaml").string();
  std::ofstream(scenario) << "name: short\nduration: 2.0\nmanoeuvre: {type: sawtooth, "
                             "excitation: 0.8, segment: 1.0}\n";
  const auto r = runCli("fit --simplified --scenario '" + scenario +
                        "' --stride 100000000 --out '" + out + "'");
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find("key '--stride'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("10 per fitted coefficient"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace motomu

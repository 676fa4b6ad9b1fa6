/// @file test_input_limits_cli.cpp
/// The hostile-user inputs of `motomu tyre`, `simulate` and `estimate`: each is refused with
/// exit status 2 and a message naming the option, file or key (never NaN output, never a
/// silently clamped number, never an overwritten input).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_runner.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;
using test_support::CliResult;
using test_support::runCli;

const std::string kTir = std::string(MOTOMU_DATA_DIR) + "/data/tyres/rear_180_55_ZR17.tir";

fs::path dir() { return test_support::testDir(); }

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = dir() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

void expectRefused(const std::string& args, const std::string& needle) {
  SCOPED_TRACE(args);
  const CliResult r = runCli(args);
  EXPECT_EQ(r.exit_code, 2) << r.all();
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
}

TEST(TyreCliLimits, CurveArgumentsOutsideTheirRangeAreRefused) {
  const std::string t = "tyre --tir '" + kTir + "' --curve ";
  expectRefused(t + "--fz 0", "--fz");
  expectRefused(t + "--fz nan", "--fz");
  expectRefused(t + "--fz -1400", "--fz");
  expectRefused(t + "--fz 1e308", "--fz");
  expectRefused(t + "--fz 1400 --kappa-max inf", "--kappa-max");
  expectRefused(t + "--fz 1400 --vx nan", "--vx");
  expectRefused(t + "--fz 1400 --pressure -1", "--pressure");
  expectRefused(t + "--fz 1400 --gamma 3", "--gamma");
  // A plausible curve still works and is finite.
  const CliResult ok = runCli(t + "--fz 1400 --n 5");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_EQ(ok.out.find("nan"), std::string::npos);
}

TEST(TyreCliLimits, AbsurdScalingAndHexNumbersAreRefused) {
  const std::string t = "tyre --tir '" + kTir + "' --curve --fz 1400 ";
  expectRefused(t + "--scale LMUX=1e308", "--scale LMUX");
  expectRefused(t + "--scale LFZO=1e-300", "--scale LFZO");
  expectRefused(t + "--scale LKX=-1", "--scale LKX");
  expectRefused(t + "--scale LKX=0x1", "decimal");
  expectRefused("tyre --tir '" + kTir + "' --mismatch --scale LMUX=0", "--scale LMUX");
  expectRefused("tyre --tir '" + kTir + "' --mismatch --fz 0", "--fz");
  const std::string hex_tir =
      writeFile("hex.tir",
                "[MODEL]\nFITTYP = 61\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\n"
                "FNOMIN = 0x10\n");
  expectRefused("tyre --tir '" + hex_tir + "' --curve --fz 1400", "hex.tir:6: key 'FNOMIN'");
  const std::string absurd_tir =
      writeFile("absurd.tir",
                "[MODEL]\nFITTYP = 61\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n[VERTICAL]\n"
                "FNOMIN = 1600\n[LONGITUDINAL_COEFFICIENTS]\nPDX1 = 1e308\n");
  expectRefused("tyre --tir '" + absurd_tir + "' --curve --fz 1400", "absurd.tir:8: key 'PDX1'");
}

TEST(TyreCliLimits, PointsRowsOutsideTheirRangeNameLineAndColumn) {
  const std::string neg =
      writeFile("neg.csv", "Fz,kappa,gamma,Vx,P\n1400,0.1,0,20,0\n-1400,0.1,0,20,0\n");
  expectRefused("tyre --tir '" + kTir + "' --points '" + neg + "'", "neg.csv:3: key 'Fz'");
  const std::string huge = writeFile("huge.csv", "Fz,kappa,gamma,Vx,P\n1e308,0.1,0,20,0\n");
  expectRefused("tyre --tir '" + kTir + "' --points '" + huge + "'", "huge.csv:2: key 'Fz'");
  const std::string hex = writeFile("hexp.csv", "Fz,kappa,gamma,Vx,P\n1400,0.1,0,20,0x10\n");
  expectRefused("tyre --tir '" + kTir + "' --points '" + hex + "'", "hexp.csv:2: key 'P'");
}

TEST(SimulateCliLimits, SeedOutOfRangeAndDirectoryAreRefused) {
  const std::string scenario =
      std::string(MOTOMU_DATA_DIR) + "/benchmarks/scenarios/paper_sawtooth.yaml";
  const std::string log = (dir() / "s.csv").string();
  expectRefused("simulate '" + scenario + "' --out '" + log + "' --seed 99999999999999999999",
                "--seed");
  expectRefused("simulate '" + scenario + "' --out '" + log + "' --seed -1", "--seed");
  expectRefused("simulate '" + dir().string() + "' --out '" + log + "'",
                dir().string() + ": is a directory");
  expectRefused("simulate '" + scenario + "' --out '" + log + "' --scale LKX=0x1", "--scale");
  EXPECT_FALSE(fs::exists(log));
  const std::string dup = writeFile("dup.yaml", "duration: 1\nduration: 2\n");
  expectRefused("simulate '" + dup + "' --out '" + log + "'",
                "dup.yaml:2: key 'duration': defined twice (first at line 1)");
}

TEST(EstimateCliLimits, OutputEqualToAnInputAndDirectoriesAreRefused) {
  const std::string log = writeFile("in.csv",
                                    "t,T1,T2,ax,omega1,omega2\n0,0,0,0,60,60\n"
                                    "0.01,0,0,0,60,60\n");
  const std::string before = test_support::readTextFile(log);
  expectRefused("estimate --log '" + log + "' --estimator ekf --out '" + log + "'", "--out");
  const std::string dotted = (dir() / "." / "in.csv").string();
  expectRefused("estimate --log '" + log + "' --estimator ekf --out '" + dotted + "'", "--out");
  EXPECT_EQ(test_support::readTextFile(log), before);  // the input is untouched
  expectRefused("estimate --log '" + log + "' --config '" + dir().string() + "' --out '" +
                    (dir() / "e.csv").string() + "'",
                "is a directory");
  expectRefused("estimate --log '" + log + "' --estimator ekf --out '" + dir().string() + "'",
                "is a directory");
  // A normal replay writes the file under its final name and leaves no temporary behind.
  const std::string out = (dir() / "est.csv").string();
  const CliResult ok =
      runCli("estimate --log '" + log + "' --estimator ekf --out '" + out + "' -q");
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir())) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  }
}

}  // namespace
}  // namespace motomu

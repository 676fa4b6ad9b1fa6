/// @file test_tyre_cli.cpp
/// Runs the `motomu tyre` binary (MOTOMU_CLI): points CSV in, full-precision CSV out that
/// matches the library bit for bit; a dry/wet curve; bad input gives exit code 2 and a message
/// naming file, line and column.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu {
namespace {

namespace fs = std::filesystem;

using test_support::CliResult;
using test_support::readTextFile;

fs::path tempDir() { return test_support::testDir(); }

std::string writeFile(const std::string& name, const std::string& text) {
  const fs::path p = tempDir() / name;
  std::ofstream(p) << text;
  return p.string();
}

std::vector<std::string> lines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string l;
  while (std::getline(in, l)) out.push_back(l);
  return out;
}

const std::string kTir =
    std::string(MOTOMU_DATA_DIR) + "/tests/data/tyres/MagicFormula61_Parameters.tir";

TEST(TyreCli, APointsFileWithAByteOrderMarkIsRead) {
  const std::string pts = writeFile("bom.csv",
                                    "\xEF\xBB\xBF"
                                    "Fz,kappa,gamma,Vx,P\n6752,0.05,0,16.7,0\n");
  const CliResult r = test_support::runCli("tyre --tir '" + kTir + "' --points '" + pts + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines(r.out).size(), 2u) << r.out;
}

TEST(TyreCli, PointsMatchTheLibraryExactly) {
  const std::string pts = writeFile("points.csv",
                                    "Fz,kappa,gamma,Vx,P\n"
                                    "6752,0.05,0,16.7,0\n"
                                    "3000,-0.3,0.05,10,200000\r\n"
                                    "\n"
                                    "9000,-1,0,-5,0\n");
  const CliResult r =
      test_support::runCli("tyre --tir '" + kTir + "' --points '" + pts + "' --scale LMUX=0.7");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto out = lines(r.out);
  ASSERT_EQ(out.size(), 4u) << r.out;
  EXPECT_EQ(out[0], "Fz,kappa,gamma,Vx,P,Fx,mux,Kxk");
  MfTyre t = MfTyre::fromFile(kTir);
  t.setScaling("LMUX", 0.7);
  const double in[3][5] = {
      {6752, 0.05, 0, 16.7, 0}, {3000, -0.3, 0.05, 10, 200000}, {9000, -1, 0, -5, 0}};
  for (int i = 0; i < 3; ++i) {
    std::vector<double> v;
    std::istringstream s(out[i + 1]);
    std::string cell;
    while (std::getline(s, cell, ',')) v.push_back(std::strtod(cell.c_str(), nullptr));
    ASSERT_EQ(v.size(), 8u) << out[i + 1];
    const auto ref =
        pureLongitudinalForce<double>(t, in[i][0], in[i][1], in[i][2], in[i][3], in[i][4]);
    EXPECT_EQ(v[0], in[i][0]);
    EXPECT_EQ(v[4], in[i][4] > 0 ? in[i][4] : 260000.0) << "P as used";  // INFLPRES
    EXPECT_EQ(v[5], ref.fx) << "%.17g round-trips exactly";
    EXPECT_EQ(v[6], ref.mux);
    EXPECT_EQ(v[7], ref.kxk);
  }
}

TEST(TyreCli, CurveDryVersusWet) {
  const std::string tir = std::string(MOTOMU_DATA_DIR) + "/data/tyres/rear_180_55_ZR17.tir";
  const CliResult dry = test_support::runCli("tyre --tir '" + tir +
                                             "' --curve --fz 1600 --kappa-min -0.2 "
                                             "--kappa-max 0.2 --n 5");
  const CliResult wet = test_support::runCli("tyre --tir '" + tir +
                                             "' --curve --fz 1600 --kappa-min -0.2 "
                                             "--kappa-max 0.2 --n 5 --scale LMUX=0.4 --simplified");
  ASSERT_EQ(dry.exit_code, 0) << dry.err;
  ASSERT_EQ(wet.exit_code, 0) << wet.err;
  const auto d = lines(dry.out), w = lines(wet.out);
  ASSERT_EQ(d.size(), 6u);
  ASSERT_EQ(w.size(), 6u);
  EXPECT_EQ(d[0], "kappa,Fx,mu");
  EXPECT_EQ(w[0], "kappa,Fx,mu,Fx_simplified,mu_simplified");
  double k = 0, fx = 0, mu = 0;
  ASSERT_EQ(std::sscanf(d[5].c_str(), "%lf,%lf,%lf", &k, &fx, &mu), 3);
  EXPECT_DOUBLE_EQ(k, 0.2);
  EXPECT_DOUBLE_EQ(mu, fx / 1600);
  EXPECT_GT(mu, 1.2);  // dry peak ~1.35 at this load
  double kw = 0, fw = 0, muw = 0, fs = 0, mus = 0;
  ASSERT_EQ(std::sscanf(w[5].c_str(), "%lf,%lf,%lf,%lf,%lf", &kw, &fw, &muw, &fs, &mus), 5);
  MfTyre t = MfTyre::fromFile(tir);
  t.setScaling("LMUX", 0.4);
  EXPECT_EQ(fw, pureLongitudinalForce<double>(t, 1600.0, 0.2, 0.0, 20.0).fx);
  EXPECT_LT(muw, 0.4 * peakFriction(MfTyre::fromFile(tir), 1600.0));  // wet peak 0.4 mu_dry
  EXPECT_LT(muw, 0.5 * mu);
  // At the reference load FNOMIN = 1600 N the simplified MF equals the full MF.
  EXPECT_NEAR(fs, fw, 1e-9);
}

TEST(TyreCli, BadPointsFileExitsTwoNamingFileLineAndColumn) {
  const std::string pts =
      writeFile("bad.csv", "Fz,kappa,gamma,Vx,P\n1000,0.1,0,10,0\n1000,abc,0,10,0\n");
  const CliResult r = test_support::runCli("tyre --tir '" + kTir + "' --points '" + pts + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(pts + ":3: key 'kappa': expected a finite number in column 2, got 'abc'"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "") << "no partial output";

  const std::string hdr = writeFile("hdr.csv", "Fz,kappa,gamma,Vx\n1000,0.1,0,10\n");
  const CliResult h = test_support::runCli("tyre --tir '" + kTir + "' --points '" + hdr + "'");
  EXPECT_EQ(h.exit_code, 2);
  EXPECT_NE(h.err.find(hdr + ":1: expected the header 'Fz,kappa,gamma,Vx,P'"), std::string::npos)
      << h.err;

  const std::string cols = writeFile("cols.csv", "Fz,kappa,gamma,Vx,P\n1000,0.1,0,10\n");
  const CliResult c = test_support::runCli("tyre --tir '" + kTir + "' --points '" + cols + "'");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find(cols + ":2: expected 5 comma-separated values"), std::string::npos) << c.err;

  const CliResult s =
      test_support::runCli("tyre --tir '" + kTir + "' --points '" + cols + "' --scale LMUY=0.5");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_NE(s.err.find("unknown scaling factor 'LMUY'"), std::string::npos) << s.err;

  const CliResult t = test_support::runCli("tyre --tir /nonexistent.tir --points '" + cols + "'");
  EXPECT_EQ(t.exit_code, 2);
  EXPECT_NE(t.err.find("/nonexistent.tir: cannot open"), std::string::npos) << t.err;
}

}  // namespace
}  // namespace motomu

/// @file test_fit_data_and_tir.cpp
/// POINTS.csv parsing and FITTED.tir writing (in-place values, comments kept, exact read-back).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/identification/fit_data.hpp"
#include "motomu/identification/mf_fit.hpp"
#include "motomu/identification/tir_writer.hpp"
#include "synthetic.hpp"

namespace motomu::identification {
namespace {

std::string parseError(const std::string& text, std::string* key = nullptr, int* line = nullptr) {
  try {
    parseFitData(text, "pts.csv");
  } catch (const InputError& e) {
    if (key) *key = e.key();
    if (line) *line = e.line();
    return e.what();
  }
  return "(no error)";
}

TEST(FitData, ParsesColumnsInAnyOrderWithDefaults) {
  const FitData d = parseFitData(
      "# synthetic\n\nkappa, Fz ,Fx,weight\r\n0.05,1600,1200.5,2\n# comment\n-0.1,800,-700,1\n",
      "pts.csv");
  EXPECT_EQ(d.target, FitTarget::kForce);
  ASSERT_EQ(d.points.size(), 2u);
  EXPECT_EQ(d.points[0].fz, 1600);
  EXPECT_EQ(d.points[0].kappa, 0.05);
  EXPECT_EQ(d.points[0].value, 1200.5);
  EXPECT_EQ(d.points[0].weight, 2);
  EXPECT_EQ(d.points[0].line, 4);
  EXPECT_EQ(d.points[1].line, 6);
  EXPECT_EQ(d.points[1].vx, 10.0);
  EXPECT_EQ(d.points[1].gamma, 0.0);
  EXPECT_EQ(d.points[1].pressure, 0.0);
  const FitData m = parseFitData("Fz,kappa,mu,gamma,Vx,P\n1000,0.1,0.9,0.02,-3,2.2e5\n", "m");
  EXPECT_EQ(m.target, FitTarget::kFriction);
  EXPECT_EQ(m.points[0].vx, -3);
  EXPECT_EQ(m.points[0].pressure, 2.2e5);
}

TEST(FitData, BadInputNamesFileLineAndColumn) {
  std::string key;
  int line = 0;
  std::string w = parseError("Fz,kappa,Fx\n1000,0.1,800\n1000,nan,800\n", &key, &line);
  EXPECT_EQ(key, "kappa");
  EXPECT_EQ(line, 3);
  EXPECT_NE(w.find("pts.csv:3"), std::string::npos) << w;
  parseError("Fz,kappa,Fx\n1000,0.1,\n", &key, &line);
  EXPECT_EQ(key, "Fx");
  w = parseError("Fz,kappa,Fx\n# nothing\n", &key);
  EXPECT_NE(w.find("no data points"), std::string::npos) << w;
  w = parseError("", &key);
  EXPECT_NE(w.find("empty file"), std::string::npos) << w;
  parseError("Fz,kappa,Fx,slip\n", &key);
  EXPECT_EQ(key, "slip");
  parseError("Fz,kappa,Fx,mu\n", &key);
  EXPECT_EQ(key, "mu");
  parseError("Fz,kappa\n", &key);
  EXPECT_EQ(key, "Fx");
  parseError("Fz,Fx\n", &key);
  EXPECT_EQ(key, "kappa");
  parseError("Fz,kappa,Fx,Fz\n", &key);
  EXPECT_EQ(key, "Fz");
  parseError("Fz,kappa,Fx\n-5,0.1,3\n", &key);
  EXPECT_EQ(key, "Fz");
  parseError("Fz,kappa,Fx,weight\n5,0.1,3,0\n", &key);
  EXPECT_EQ(key, "weight");
  parseError("Fz,kappa,Fx,P\n5,0.1,3,-1\n", &key);
  EXPECT_EQ(key, "P");
  parseError("Fz,kappa,Fx\n5,0.1\n", &key, &line);
  EXPECT_EQ(line, 2);
  parseError("Fz,kappa,Fx\n5,0.1,inf\n", &key);
  EXPECT_EQ(key, "Fx");
}

TEST(TirWriter, FormatsShortestRoundTrip) {
  for (double v : {0.1, 1.0 / 3.0, 25.939, -4.2327e-7, 1e22, 3.0}) {
    const std::string s = formatNumber(v);
    EXPECT_EQ(std::stod(s), v) << s;
    EXPECT_EQ(s.find_first_not_of("0123456789+-.e"), std::string::npos) << s;
  }
  EXPECT_THROW(formatNumber(std::nan("")), std::invalid_argument);
}

TEST(TirWriter, ReplacesInPlaceKeepsCommentsAndAppendsMissingKeys) {
  const std::string base =
      "[MODEL]\r\nFITTYP = 61 $ version\r\n[DIMENSION]\r\nUNLOADED_RADIUS = 0.3\r\n"
      "[VERTICAL]\r\nFNOMIN = 1600\r\n[SCALING_COEFFICIENTS]\r\n"
      "LMUX                     = 1                    $Scale factor of Fx peak friction\r\n"
      "LCX = 1\r\n[LONGITUDINAL_COEFFICIENTS]\r\nPCX1 = 1.6 ! shape\r\nPKX1 = 25\r\n";
  const TirFile parsed = parseTirText(base, "base.tir");
  const std::string out = fittedTirText(
      base, parsed, {{"LMUX", 0.123456789012345}, {"LKX", 1.25}, {"PKX1", 30.5}, {"PEX1", 0.2}},
      "fitted by a test\nsecond line");
  EXPECT_NE(out.find("$ fitted by a test\r\n$ second line\r\n[MODEL]"), std::string::npos) << out;
  EXPECT_NE(out.find("LMUX                     = 0.123456789012345    $Scale factor of Fx peak "
                     "friction\r\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("PCX1 = 1.6 ! shape\r\n"), std::string::npos);
  EXPECT_NE(out.find("FITTYP = 61 $ version\r\n"), std::string::npos);
  EXPECT_NE(out.find("LCX = 1\r\nLKX = 1.25 $fitted"), std::string::npos) << out;
  EXPECT_NE(out.find("PKX1 = 30.5\r\nPEX1 = 0.2 $fitted"), std::string::npos) << out;
  const MfTyre t = MfTyre::fromTir(parseTirText(out, "out.tir"));
  EXPECT_EQ(t.lmux, 0.123456789012345);
  EXPECT_EQ(t.lkx, 1.25);
  EXPECT_EQ(t.pkx1, 30.5);
  EXPECT_EQ(t.pex1, 0.2);
  EXPECT_EQ(t.pcx1, 1.6);
  // A missing section is appended.
  const std::string no_section =
      "[MODEL]\nFITTYP = 61\n[DIMENSION]\nUNLOADED_RADIUS = 0.3\n"
      "[VERTICAL]\nFNOMIN = 1600";
  const std::string out2 =
      fittedTirText(no_section, parseTirText(no_section, "b"), {{"LMUX", 0.5}}, "");
  EXPECT_EQ(MfTyre::fromTir(parseTirText(out2, "o")).lmux, 0.5);
  EXPECT_NE(out2.find("FNOMIN = 1600\n[SCALING_COEFFICIENTS]\nLMUX = 0.5"), std::string::npos)
      << out2;
}

/// Fit, write FITTED.tir, read it back: the same tyre, bit for bit, and every other line of the
/// base file unchanged.
TEST(TirWriter, FittedFileReproducesTheFit) {
  const std::string base_path = test_support::rearTyrePath();
  MfTyre truth = MfTyre::fromFile(base_path);
  truth.lmux = 0.63;
  truth.lkx = 0.9;
  truth.pdx2 = -0.1;
  const FitData d = test_support::syntheticFrictionData(
      truth, {900, 1600, 2300}, test_support::slipGrid(-0.3, 0.3, 25), 0.01, 11);
  MfFitOptions o;
  o.parameters = {"LMUX", "LKX", "PDX2"};
  const MfFitResult r = fitMagicFormula(MfTyre::fromFile(base_path), d, o);
  const auto dir = test_support::testDir();
  const std::string out = (dir / "FITTED.tir").string();
  std::map<std::string, double> values;
  for (const FittedParameter& p : r.parameters) values[p.name] = p.value;
  writeFittedTir(base_path, out, values, "round trip");
  const MfTyre back = MfTyre::fromFile(out);
  EXPECT_EQ(back.lmux, r.tyre.lmux);
  EXPECT_EQ(back.lkx, r.tyre.lkx);
  EXPECT_EQ(back.pdx2, r.tyre.pdx2);
  const Eigen::VectorXd y_fit = modelValues(r.tyre, d), y_back = modelValues(back, d);
  EXPECT_EQ((y_fit - y_back).cwiseAbs().maxCoeff(), 0.0);
  // Other lines unchanged.
  std::istringstream a(test_support::readTextFile(base_path)), b(test_support::readTextFile(out));
  std::string la, lb;
  std::getline(b, lb);  // the comment line
  EXPECT_EQ(lb, "$ round trip");
  int changed = 0, same = 0;
  while (std::getline(a, la)) {
    std::getline(b, lb);
    (la == lb ? same : changed)++;
  }
  EXPECT_EQ(changed, 3);
  EXPECT_GT(same, 20);
}

}  // namespace
}  // namespace motomu::identification

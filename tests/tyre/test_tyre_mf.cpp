/// @file test_tyre_mf.cpp
/// The full Magic Formula F_x0 against (a) the independent Python transcription
/// scripts/mf_reference.py (tests/data/mf_reference.csv, every public TNO file and the motomu
/// default tyres, relative 1e-6), (b) values worked out by hand for PacejkaBook_Defaults.tir.
///
/// Cross-check with a public implementation: the equations, the sign conventions
/// (sgn(D_x) = +1 at 0, sgn(kappa_x) = +1 at 0), A_mu = 1 (lambda'_mux = LMUX) and the sign
/// flip of the whole F_x0 for V_x < 0 were compared line by line with MFeval's calculateFx0
/// as ported in matheusft/MFeval_julia (src/solver/Fx0.jl, src/solver/basic_vars.jl); they
/// agree except that MFeval clips E_x <= 1 when its limit checks are on (we never clip) and
/// applies a low-speed reduction of S_Hx/S_Vx below VXLOW (not part of F_x0 here).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "motomu/tyre/tyre.hpp"

namespace motomu {
namespace {

const char* kScales[] = {"LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX"};

TEST(MfReference, AgreesWithIndependentPythonTranscription) {
  const std::string path = std::string(MOTOMU_TEST_DATA_DIR) + "/mf_reference.csv";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::string line;
  std::getline(in, line);
  ASSERT_EQ(line, "file,Fz,kappa,gamma,Vx,P,LFZO,LCX,LMUX,LEX,LKX,LHX,LVX,Fx,mux,Kxk");
  std::map<std::string, MfTyre> tyres;
  std::map<std::string, int> rows_per_file;
  int rows = 0;
  double worst_rel = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string file, cell;
    std::getline(s, file, ',');
    std::vector<double> v;
    while (std::getline(s, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 15u) << line;
    if (!tyres.count(file))
      tyres[file] = MfTyre::fromFile(std::string(MOTOMU_DATA_DIR) + "/" + file);
    MfTyre t = tyres[file];
    for (int i = 0; i < 7; ++i) t.setScaling(kScales[i], v[5 + i]);
    const LongitudinalForce<double> r =
        pureLongitudinalForce<double>(t, v[0], v[1], v[2], v[3], v[4]);
    const double ref_fx = v[12], ref_mux = v[13], ref_kxk = v[14];
    // Relative 1e-6 with absolute floors for ~0 values: 1e-6 N, 1e-9, 1e-6 N.
    EXPECT_NEAR(r.fx, ref_fx, 1e-6 * std::max(std::abs(ref_fx), 1.0)) << line;
    EXPECT_NEAR(r.mux, ref_mux, 1e-6 * std::max(std::abs(ref_mux), 1e-3)) << line;
    EXPECT_NEAR(r.kxk, ref_kxk, 1e-6 * std::max(std::abs(ref_kxk), 1.0)) << line;
    if (std::abs(ref_fx) > 1.0) worst_rel = std::max(worst_rel, std::abs(r.fx / ref_fx - 1));
    ++rows;
    ++rows_per_file[file];
  }
  EXPECT_EQ(rows, 2024);
  EXPECT_EQ(tyres.size(), 8u);  // 6 public TNO samples + 2 motomu defaults
  for (const auto& [file, n] : rows_per_file) EXPECT_EQ(n, 253) << file;
  // Same equations in the same double arithmetic: far tighter than the 1e-6 requirement.
  EXPECT_LT(worst_rel, 1e-12);
}

MfTyre book() {
  return MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/PacejkaBook_Defaults.tir");
}

// PacejkaBook_Defaults.tir: PCX1 = 1.6, PDX1 = 1, PDX2 = -0.1, PKX1 = 16, every other
// longitudinal coefficient 0, FNOMIN = 4000 N, LFZO = 1, INFLPRES = NOMPRES.
TEST(MfByHand, PacejkaBookDefaultsAtNominalLoad) {
  const MfTyre t = book();
  // F_z = 4000: dfz = 0, mu_x = 1, D_x = 4000, K_xk = 16 * 4000 = 64000, C_x = 1.6,
  // B_x = 64000 / (6400 + 1e-6) = 9.99999999844, E_x = 0, S_Hx = S_Vx = 0.
  const auto r0 = pureLongitudinalForce<double>(t, 4000.0, 0.0, 0.0, 20.0);
  EXPECT_DOUBLE_EQ(r0.fx, 0.0);
  EXPECT_DOUBLE_EQ(r0.mux, 1.0);
  EXPECT_DOUBLE_EQ(r0.kxk, 64000.0);
  // kappa = 0.1: B kappa = 1, atan 1 = pi/4, F_x = 4000 sin(0.4 pi) = 4000 * 0.95105651630
  //   = 3804.2260652 N; the epsilon lowers it by 1.5e-7 N to 3804.2260650 N.
  EXPECT_NEAR(pureLongitudinalForce<double>(t, 4000.0, 0.1, 0.0, 20.0).fx, 3804.2260650, 1e-6);
  // Braking is antisymmetric (E = 0, no shifts).
  EXPECT_NEAR(pureLongitudinalForce<double>(t, 4000.0, -0.1, 0.0, 20.0).fx, -3804.2260650, 1e-6);
  // Peak: C atan(B kappa) = pi/2 at kappa* = tan(pi/3.2)/10 = 0.149661, F_x = D_x = 4000 N.
  EXPECT_NEAR(pureLongitudinalForce<double>(t, 4000.0, 0.149660576266549, 0.0, 20.0).fx, 4000.0,
              1e-6);
  // Locked wheel kappa = -1: atan(-10) = -1.4711277, 1.6 * that = -2.3538043,
  // sin = -0.7087949, F_x = -2835.180 N.
  EXPECT_NEAR(pureLongitudinalForce<double>(t, 4000.0, -1.0, 0.0, 20.0).fx, -2835.1796, 1e-4);
  // Small slip: F_x ~ K_xk kappa.
  EXPECT_NEAR(pureLongitudinalForce<double>(t, 4000.0, 1e-6, 0.0, 20.0).fx, 0.064, 1e-9);
}

TEST(MfByHand, PacejkaBookDefaultsAtHalfLoad) {
  const MfTyre t = book();
  // F_z = 2000: dfz = -0.5, mu_x = 1 + 0.05 = 1.05, D_x = 2100, K_xk = 32000,
  // B_x = 32000 / 3360 = 9.52380952. kappa = 0.05: B kappa = 0.476190, atan = 0.444419,
  // 1.6 atan = 0.711071, sin = 0.652645, F_x = 1370.555 N.
  const auto r = pureLongitudinalForce<double>(t, 2000.0, 0.05, 0.0, 20.0);
  EXPECT_DOUBLE_EQ(r.mux, 1.05);
  EXPECT_DOUBLE_EQ(r.kxk, 32000.0);
  EXPECT_NEAR(r.fx, 2100.0 * std::sin(1.6 * std::atan(32000.0 / 3360.0 * 0.05)), 1e-6);
  EXPECT_NEAR(r.fx, 1370.555, 1e-3);
  EXPECT_DOUBLE_EQ(peakFriction(t, 2000.0), 1.05);
  EXPECT_DOUBLE_EQ(peakFriction(t, 6000.0), 0.95);
}

TEST(MfByHand, ScalingFactorsAndPressure) {
  MfTyre t = book();
  t.setScaling("LMUX", 0.5);  // wet road: peak halves, slope at 0 stays
  const auto r = pureLongitudinalForce<double>(t, 4000.0, 0.05, 0.0, 20.0);
  EXPECT_DOUBLE_EQ(r.mux, 0.5);
  EXPECT_DOUBLE_EQ(r.kxk, 64000.0);
  // With D_x = 2000, B_x = 20: the peak moves to kappa = tan(pi/3.2)/20 and equals 2000 N.
  EXPECT_NEAR(pureLongitudinalForce<double>(t, 4000.0, 0.149660576266549 / 2, 0.0, 20.0).fx, 2000.0,
              1e-6);
  // Pressure: PacejkaBook has PPX = 0, so any pressure gives the same force.
  const double f0 = pureLongitudinalForce<double>(t, 4000.0, 0.05, 0.0, 20.0, 0.0).fx;
  EXPECT_DOUBLE_EQ(pureLongitudinalForce<double>(t, 4000.0, 0.05, 0.0, 20.0, 300000.0).fx, f0);

  // MF 6.1 sample with pressure terms: dpi = (P - NOMPRES)/NOMPRES enters mu_x and K_xk.
  const MfTyre m61 =
      MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/MagicFormula61_Parameters.tir");
  const double p = 1.1 * 260000;  // dpi = 0.1
  const auto a = pureLongitudinalForce<double>(m61, 6752.0, 0.0, 0.0, 20.0, p);
  EXPECT_NEAR(a.mux, 1.173695 * (1 - 0.05834908 * 0.1 + 0.5164408 * 0.01), 1e-12);
  EXPECT_NEAR(a.kxk, 6752.0 * 50.35196 * (1 - 1.043804 * 0.1 - 0.1445248 * 0.01), 1e-8);
  // P = 0 means INFLPRES (= NOMPRES here): dpi = 0.
  EXPECT_DOUBLE_EQ(pureLongitudinalForce<double>(m61, 6752.0, 0.0, 0.0, 20.0, 0.0).mux, 1.173695);
  EXPECT_DOUBLE_EQ(effectivePressure(m61, 0.0), 260000);
  EXPECT_DOUBLE_EQ(effectivePressure(m61, 2e5), 2e5);
  // MF 5.2: pressure ignored.
  const MfTyre m52 =
      MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/MagicFormula52_Parameters.tir");
  EXPECT_DOUBLE_EQ(pureLongitudinalForce<double>(m52, 5000.0, 0.1, 0.0, 20.0, 1e5).fx,
                   pureLongitudinalForce<double>(m52, 5000.0, 0.1, 0.0, 20.0, 4e5).fx);
}

TEST(MfProperties, NegativeSpeedFlipsTheWholeForce) {
  const MfTyre t =
      MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/TNO_car205_60R15_MF62.tir");
  for (double kappa : {-0.5, -0.05, 0.0, 0.03, 0.4}) {
    const double fwd = pureLongitudinalForce<double>(t, 3500.0, kappa, 0.02, 15.0).fx;
    const double bwd = pureLongitudinalForce<double>(t, 3500.0, kappa, 0.02, -15.0).fx;
    EXPECT_EQ(bwd, -fwd) << kappa;
  }
  // At kappa = 0 the force is not 0: the shifts S_Hx, S_Vx act (and flip with V_x).
  EXPECT_NE(pureLongitudinalForce<double>(t, 3500.0, 0.0, 0.0, 15.0).fx, 0.0);
}

TEST(MfProperties, ZeroLoadGivesZeroForceAndNoNaN) {
  for (const char* f : {"MagicFormula52_Parameters.tir", "MagicFormula61_Parameters.tir",
                        "TNO_car205_60R15_MF62.tir"}) {
    const MfTyre t = MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/" + f);
    for (double kappa : {-1.0, 0.0, 0.2}) {
      const auto r = pureLongitudinalForce<double>(t, 0.0, kappa, 0.0, 10.0);
      EXPECT_EQ(r.fx, 0.0) << f;
      EXPECT_EQ(r.kxk, 0.0) << f;
      EXPECT_TRUE(std::isfinite(r.mux)) << f;
    }
  }
}

TEST(MfProperties, CamberReducesFrictionViaPdx3) {
  const MfTyre t =
      MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/MagicFormula61_Parameters.tir");
  const double g = 0.1;
  EXPECT_NEAR(peakFriction(t, 6752.0, g), 1.173695 * (1 + 1.405534 * g * g), 1e-12);
  EXPECT_DOUBLE_EQ(peakFriction(t, 6752.0, g), peakFriction(t, 6752.0, -g));
}

}  // namespace
}  // namespace motomu

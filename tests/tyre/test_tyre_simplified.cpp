/// @file test_tyre_simplified.cpp
/// SimplifiedMf::fromTyre (the documented derivation rule), its properties (slope K_x kept
/// when mu_max changes, peak mu_max F_z reached), its stiffness laws and its mismatch to the
/// full MF for the default motorcycle tyres (docs/tyre_models.md quotes these numbers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "derivative_check.hpp"
#include "motomu/core/autodiff.hpp"
#include "motomu/core/error.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu {
namespace {

MfTyre defaultTyre(const std::string& name) {
  return MfTyre::fromFile(std::string(MOTOMU_DATA_DIR) + "/data/tyres/" + name);
}

/// max |F_x,simplified - F_x,full| over kappa in [-0.3, 0.3] (step 1e-4) at load fz, gamma = 0.
double mismatch(const MfTyre& t, const SimplifiedMf& s, double fz, double mu_max,
                double* at_kappa = nullptr) {
  double worst = 0;
  for (int i = -3000; i <= 3000; ++i) {
    const double k = i * 1e-4;
    const double d =
        std::abs(s.fx(fz, k, mu_max) - pureLongitudinalForce<double>(t, fz, k, 0.0, 10.0).fx);
    if (d > worst) {
      worst = d;
      if (at_kappa) *at_kappa = k;
    }
  }
  return worst;
}

TEST(SimplifiedMf, RuleOnTheDefaultFrontTyre) {
  const MfTyre t = defaultTyre("front_120_70_ZR17.tir");
  const SimplifiedMf s = SimplifiedMf::fromTyre(t);
  EXPECT_DOUBLE_EQ(s.c, 1.6064);                       // PCX1 LCX
  EXPECT_DOUBLE_EQ(s.e_drive, 0.0263 * (1 - 1.1268));  // PEX1 (1 - PEX4) at dfz = 0
  EXPECT_DOUBLE_EQ(s.e_brake, 0.0263 * (1 + 1.1268));
  EXPECT_FALSE(s.e_limited);
  EXPECT_DOUBLE_EQ(s.fz0, 1100);
  EXPECT_DOUBLE_EQ(s.kx1, 25.939);
  EXPECT_DOUBLE_EQ(s.kx2, -4.2327);
  EXPECT_DOUBLE_EQ(s.kx3, 0.33686);
  EXPECT_EQ(s.stiffness_law, SlipStiffnessLaw::kFull);

  SimplifiedMfOptions o;
  o.sign_dependent_curvature = false;
  o.reference_load = 1258.5;  // static front load of the default bike
  const SimplifiedMf u = SimplifiedMf::fromTyre(t, o);
  const double dfz = (1258.5 - 1100.0) / 1100.0;
  EXPECT_DOUBLE_EQ(u.e_drive, (0.0263 + 0.27056 * dfz - 0.076882 * dfz * dfz) * (1 - 1.1268));
  EXPECT_EQ(u.e_brake, u.e_drive);
}

TEST(SimplifiedMf, EqualsFullMfAtTheReferenceLoad) {
  // No shifts, no camber: at F_z = F_r and mu_max = mu_x(F_r) the two models coincide.
  for (const char* name : {"front_120_70_ZR17.tir", "rear_180_55_ZR17.tir"}) {
    const MfTyre t = defaultTyre(name);
    for (double f_ref : {0.0, 1300.0}) {
      SimplifiedMfOptions o;
      o.reference_load = f_ref;
      const SimplifiedMf s = SimplifiedMf::fromTyre(t, o);
      const double fz = f_ref > 0 ? f_ref : t.fnomin;
      EXPECT_LT(mismatch(t, s, fz, peakFriction(t, fz)), 1e-9) << name << " " << f_ref;
    }
  }
}

TEST(SimplifiedMf, SlopeKeptAndPeakLoweredByMuMax) {
  const SimplifiedMf s = SimplifiedMf::fromTyre(defaultTyre("rear_180_55_ZR17.tir"));
  const double fz = 1500;
  const double kx = s.slipStiffness(fz);
  for (double mu : {1.3, 0.8, 0.3}) {
    // Slope at the origin is K_x for every mu_max (relative 1e-6 from B kappa ~ 3e-6).
    EXPECT_NEAR(s.fx(fz, 1e-7, mu) / 1e-7, kx, 1e-6 * kx) << mu;
    EXPECT_NEAR(s.fx(fz, -1e-7, mu) / -1e-7, kx, 1e-6 * kx) << mu;
    // Peak mu_max F_z is reached (C > 1) and never exceeded, in both directions.
    double peak_drive = 0, peak_brake = 0;
    for (int i = 1; i <= 100000; ++i) {
      peak_drive = std::max(peak_drive, s.fx(fz, i * 1e-5, mu));
      peak_brake = std::max(peak_brake, -s.fx(fz, -i * 1e-5, mu));
    }
    EXPECT_NEAR(peak_drive, mu * fz, 1e-6 * mu * fz) << mu;
    EXPECT_NEAR(peak_brake, mu * fz, 1e-6 * mu * fz) << mu;
    EXPECT_LE(peak_drive, mu * fz * (1 + 1e-12));
  }
  // Lower mu_max: lower force beyond the linear range.
  EXPECT_LT(s.fx(fz, 0.1, 0.4), s.fx(fz, 0.1, 1.0));
  // Zero load or zero friction: zero force, no NaN.
  EXPECT_EQ(s.fx(0.0, 0.2, 1.0), 0.0);
  EXPECT_EQ(s.fx(1500.0, 0.2, 0.0), 0.0);
}

TEST(SimplifiedMf, StiffnessLaws) {
  const MfTyre t = defaultTyre("front_120_70_ZR17.tir");
  SimplifiedMfOptions o;
  for (double fz : {400.0, 1100.0, 2200.0}) {
    const double dfz = (fz - 1100.0) / 1100.0;
    o.stiffness_law = SlipStiffnessLaw::kFull;
    EXPECT_NEAR(SimplifiedMf::fromTyre(t, o).slipStiffness(fz),
                pureLongitudinalForce<double>(t, fz, 0.0, 0.0, 10.0).kxk, 1e-9 * fz);
    o.stiffness_law = SlipStiffnessLaw::kLinear;
    EXPECT_NEAR(SimplifiedMf::fromTyre(t, o).slipStiffness(fz), fz * (25.939 - 4.2327 * dfz),
                1e-9 * fz);
    o.stiffness_law = SlipStiffnessLaw::kProportional;
    EXPECT_NEAR(SimplifiedMf::fromTyre(t, o).slipStiffness(fz), fz * 25.939, 1e-9 * fz);
  }
  // LKX scales every law; pressure factor folded into kx1, kx2 for MF 6.1 files.
  MfTyre scaled = t;
  scaled.setScaling("LKX", 0.5);
  EXPECT_DOUBLE_EQ(SimplifiedMf::fromTyre(scaled).slipStiffness(1100.0), 0.5 * 1100 * 25.939);
  MfTyre p =
      MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/MagicFormula61_Parameters.tir");
  p.inflpres = 1.1 * p.nompres;
  const SimplifiedMf sp = SimplifiedMf::fromTyre(p);
  EXPECT_NEAR(sp.slipStiffness(5000.0), pureLongitudinalForce<double>(p, 5000.0, 0.0, 0.0, 1.0).kxk,
              1e-9 * 5000);
}

TEST(SimplifiedMf, RejectsShapeFactorOutsideOneToTwoAndLimitsE) {
  MfTyre t = defaultTyre("front_120_70_ZR17.tir");
  for (double c : {0.9, 1.0, 2.0, 2.3}) {
    t.pcx1 = c;
    try {
      SimplifiedMf::fromTyre(t);
      FAIL() << c;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), "PCX1");
      EXPECT_NE(std::string(e.what()).find("1 < C = PCX1 LCX < 2"), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("front_120_70_ZR17.tir"), std::string::npos);
    }
  }
  t.pcx1 = 1.6;
  t.pex1 = 0.8;  // E_brake = 0.8 (1 + 1.1268) = 1.70 > 1 -> limited to 1; E_drive stays
  const SimplifiedMf s = SimplifiedMf::fromTyre(t);
  EXPECT_TRUE(s.e_limited);
  EXPECT_EQ(s.e_brake, 1.0);
  EXPECT_DOUBLE_EQ(s.e_drive, 0.8 * (1 - 1.1268));
  SimplifiedMfOptions bad;
  bad.reference_load = -1;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  EXPECT_THROW(SimplifiedMf::fromTyre(t, bad), std::invalid_argument);
}

// The mismatch numbers of docs/tyre_models.md ("Mismatch"): max |dF_x| over kappa in
// [-0.3, 0.3] with mu_max = mu_x(F_z) of the full MF (shape error only) at 0.5, 1 and 1.5 F_z0.
TEST(SimplifiedMf, MismatchToFullMfOfTheDefaultTyres) {
  struct Row {
    const char* file;
    SlipStiffnessLaw law;
    double fz_factor;
    double expected;  ///< N, as quoted in docs/tyre_models.md
  };
  const Row rows[] = {
      {"front_120_70_ZR17.tir", SlipStiffnessLaw::kFull, 0.5, 29.37},
      {"front_120_70_ZR17.tir", SlipStiffnessLaw::kFull, 1.5, 85.29},
      {"front_120_70_ZR17.tir", SlipStiffnessLaw::kLinear, 0.5, 61.68},
      {"front_120_70_ZR17.tir", SlipStiffnessLaw::kProportional, 1.5, 89.55},
      {"rear_180_55_ZR17.tir", SlipStiffnessLaw::kFull, 0.5, 42.45},
      {"rear_180_55_ZR17.tir", SlipStiffnessLaw::kFull, 1.5, 122.22},
  };
  for (const Row& r : rows) {
    const MfTyre t = defaultTyre(r.file);
    SimplifiedMfOptions o;
    o.stiffness_law = r.law;
    const SimplifiedMf s = SimplifiedMf::fromTyre(t, o);
    const double fz = r.fz_factor * t.fnomin;
    double at = 0;
    const double m = mismatch(t, s, fz, peakFriction(t, fz), &at);
    std::printf(
        "mismatch %s law=%s Fz=%.0f N: max|dFx| = %.2f N (%.2f %% of mu Fz) at kappa=%.4f\n",
        r.file, toString(r.law), fz, m, 100 * m / (peakFriction(t, fz) * fz), at);
    EXPECT_NEAR(m, r.expected, 0.01) << r.file << " " << toString(r.law) << " " << r.fz_factor;
    EXPECT_GT(m, 1e-3) << "away from the reference load the models differ";
  }
}

TEST(SimplifiedMf, AutoDiffDerivativesMatchDifferences) {
  // The force's AD derivatives (the chain rule through d, B and kappa) against central
  // differences in (F_z, kappa, mu_max, k), at zero slip, small slip, near the peak in drive
  // and brake, a locked wheel (kappa = -1), with E != 0 on both sides.
  SimplifiedMf s = SimplifiedMf::fromTyre(defaultTyre("rear_180_55_ZR17.tir"));
  s.e_drive = 0.3;
  s.e_brake = -0.4;
  using Ad = AdScalar<4>;
  const auto force = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd f(1);
    f(0) = s.fx(v(0), v(1), v(2), v(3));
    return f;
  };
  for (const double kappa : {0.0, 0.01, -0.01, 0.08, -0.08, 0.3, -1.0}) {
    for (const double mu : {0.3, 1.2}) {
      for (const double k : {0.7, 1.3}) {
        Eigen::VectorXd x(4);
        x << 1700.0, kappa, mu, k;
        const Ad f = s.fx(Ad(x(0), 4, 0), Ad(x(1), 4, 1), Ad(x(2), 4, 2), Ad(x(3), 4, 3));
        EXPECT_DOUBLE_EQ(f.value(), s.fx(x(0), x(1), x(2), x(3)));
        const Eigen::MatrixXd jac = f.derivatives().transpose();
        test::expectJacobianMatchesDifferences(jac, force, x,
                                               "kappa " + std::to_string(kappa) + " mu " +
                                                   std::to_string(mu) + " k " + std::to_string(k));
      }
    }
  }
}

}  // namespace
}  // namespace motomu

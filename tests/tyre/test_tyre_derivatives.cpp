/// @file test_tyre_derivatives.cpp
/// Exact derivatives from the templated tyre models (Eigen's AutoDiffScalar) against central
/// finite differences: dFx/dkappa, dFx/dFz, dFx/dmu_max of the simplified MF and dFx/dkappa,
/// dFx/dFz of the full MF, including kappa = 0, large |kappa| (up to -8 and 12) and the locked
/// wheel (-1).
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <string>
#include <unsupported/Eigen/AutoDiff>

#include "derivative_check.hpp"
#include "motomu/tyre/tyre.hpp"

namespace motomu {
namespace {

using Ad3 = Eigen::AutoDiffScalar<Eigen::Vector3d>;
using Ad2 = Eigen::AutoDiffScalar<Eigen::Vector2d>;

/// kappa = 0 (where E switches with sgn kappa), the locked wheel (-1) and large |kappa| as a
/// pull-away or a slide below v_min gives them (kappa = (omega r - v)/v_min).
const double kKappas[] = {-8.0,  -1.0, -0.9, -0.3, -0.08, -0.01, 0.0,
                          0.004, 0.05, 0.2,  0.9,  3.0,   12.0};

MfTyre tyreFile(const std::string& path) { return MfTyre::fromFile(path); }

/// |a - b| <= rel * max(|b|, floor)
void expectClose(double ad, double fd, double rel, double floor, const std::string& what) {
  EXPECT_NEAR(ad, fd, rel * std::max(std::abs(fd), floor)) << what;
}

TEST(TyreDerivatives, SimplifiedMfAgainstCentralDifferences) {
  for (const char* file : {"front_120_70_ZR17.tir", "rear_180_55_ZR17.tir"}) {
    const MfTyre t = tyreFile(std::string(MOTOMU_DATA_DIR) + "/data/tyres/" + file);
    for (SlipStiffnessLaw law :
         {SlipStiffnessLaw::kFull, SlipStiffnessLaw::kLinear, SlipStiffnessLaw::kProportional}) {
      SimplifiedMfOptions o;
      o.stiffness_law = law;
      const SimplifiedMf s = SimplifiedMf::fromTyre(t, o);
      for (double fz : {300.0, 1200.0, 2500.0}) {
        for (double mu : {0.25, 1.0, 1.4}) {
          for (double kappa : kKappas) {
            const Ad3 k(kappa, 3, 0), f(fz, 3, 1), m(mu, 3, 2);
            const Ad3 fx = s.fx(f, k, m);
            const std::string where = std::string(file) + " law=" + toString(law) +
                                      " Fz=" + std::to_string(fz) + " mu=" + std::to_string(mu) +
                                      " kappa=" + std::to_string(kappa);
            EXPECT_DOUBLE_EQ(fx.value(), s.fx(fz, kappa, mu)) << where;
            // Differences in (kappa, F_z, mu), steps 1e-7, 1e-4 F_z, 1e-6.
            const Eigen::MatrixXd fd = test::centralDifferences(
                [&](const Eigen::VectorXd& v) {
                  return Eigen::VectorXd::Constant(1, s.fx(v(1), v(0), v(2)));
                },
                Eigen::Vector3d(kappa, fz, mu), Eigen::Vector3d(1e-7, 1e-4 * fz, 1e-6));
            const double dk = fd(0, 0), df = fd(0, 1), dm = fd(0, 2);
            expectClose(fx.derivatives()(0), dk, 1e-5, 10.0, "dFx/dkappa " + where);
            expectClose(fx.derivatives()(1), df, 1e-5, 1e-2, "dFx/dFz " + where);
            expectClose(fx.derivatives()(2), dm, 1e-5, 1.0, "dFx/dmu " + where);
          }
        }
      }
      // slipStiffness(F_z) derivative.
      const Ad2 f(1400.0, 2, 0);
      const Eigen::MatrixXd fd = test::centralDifferences(
          [&](const Eigen::VectorXd& v) {
            return Eigen::VectorXd::Constant(1, s.slipStiffness(v(0)));
          },
          Eigen::VectorXd::Constant(1, 1400.0), Eigen::VectorXd::Constant(1, 0.1));
      expectClose(s.slipStiffness(f).derivatives()(0), fd(0, 0), 1e-7, 1.0, "dKx/dFz");
    }
  }
}

TEST(TyreDerivatives, FullMfAgainstCentralDifferences) {
  const std::string shared = MOTOMU_SHARED_TYRES_DIR;
  const std::string data = std::string(MOTOMU_DATA_DIR) + "/data/tyres/";
  for (const std::string& path :
       {data + "front_120_70_ZR17.tir", data + "rear_180_55_ZR17.tir",
        shared + "/TNO_car205_60R15_MF62.tir", shared + "/MagicFormula52_Parameters.tir",
        shared + "/MagicFormula61_Parameters.tir"}) {
    const MfTyre t = tyreFile(path);
    auto f = [&](double fz, double kappa, double gamma, double vx) {
      return pureLongitudinalForce<double>(t, fz, kappa, gamma, vx, 0.0);
    };
    for (double fz_factor : {0.3, 1.0, 1.7}) {
      const double fz = fz_factor * t.fnomin;
      for (double gamma : {0.0, 0.1}) {
        for (double vx : {12.0, -4.0}) {
          for (double kappa : kKappas) {
            const Ad2 k(kappa, 2, 0), z(fz, 2, 1), g(gamma), v(vx);
            const LongitudinalForce<Ad2> r = pureLongitudinalForce<Ad2>(t, z, k, g, v, 0.0);
            const std::string where =
                path + " Fz=" + std::to_string(fz) + " gamma=" + std::to_string(gamma) +
                " vx=" + std::to_string(vx) + " kappa=" + std::to_string(kappa);
            EXPECT_DOUBLE_EQ(r.fx.value(), f(fz, kappa, gamma, vx).fx) << where;
            // Differences in (kappa, F_z), steps 1e-7 and 1e-4 F_z; rows F_x, mu_x.
            const auto fx_mux = [&](const Eigen::VectorXd& v) {
              const LongitudinalForce<double> lf = f(v(1), v(0), gamma, vx);
              return Eigen::Vector2d(lf.fx, lf.mux).eval();
            };
            const Eigen::Vector2d steps(1e-7, 1e-4 * fz);
            const Eigen::MatrixXd fd =
                test::centralDifferences(fx_mux, Eigen::Vector2d(kappa, fz), steps);
            const double dk = fd(0, 0), df = fd(0, 1);
            expectClose(r.fx.derivatives()(0), dk, 1e-5, 10.0, "dFx/dkappa " + where);
            expectClose(r.fx.derivatives()(1), df, 1e-5, 1e-2, "dFx/dFz " + where);
            // mu_x and K_xk depend on F_z only.
            const double dmu =
                test::centralDifferences(fx_mux, Eigen::Vector2d(0.0, fz), steps)(1, 1);
            expectClose(r.mux.derivatives()(1), dmu, 1e-6, 1e-7, "dmux/dFz " + where);
            EXPECT_EQ(r.mux.derivatives()(0), 0.0);
          }
        }
      }
    }
  }
}

TEST(TyreDerivatives, SlopeAtZeroSlipIsTheSlipStiffness) {
  // dFx/dkappa at kappa_x = 0 is K_xk C_x D_x / (C_x D_x + eps) = K_xk to ~1e-9 relative.
  const MfTyre t = tyreFile(std::string(MOTOMU_DATA_DIR) + "/data/tyres/rear_180_55_ZR17.tir");
  for (double fz : {500.0, 1600.0, 2600.0}) {
    const Ad2 k(0.0, 2, 0), z(fz), g(0.0), v(10.0);
    const LongitudinalForce<Ad2> r = pureLongitudinalForce<Ad2>(t, z, k, g, v);
    EXPECT_NEAR(r.fx.derivatives()(0), r.kxk.value(), 1e-8 * r.kxk.value());
    const SimplifiedMf s = SimplifiedMf::fromTyre(t);
    const Ad3 ks(0.0, 3, 0), fs(fz), ms(0.7);
    EXPECT_NEAR(s.fx(fs, ks, ms).derivatives()(0), s.slipStiffness(fz), 1e-8 * s.slipStiffness(fz));
  }
}

}  // namespace
}  // namespace motomu

/// @file test_mf_fit.cpp
/// Magic Formula identification: AD Jacobian against finite differences, recovery of known
/// parameters with 95 % interval coverage over seeds, Huber loss with outliers, global stage,
/// NLopt local algorithms, identifiability errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/identification/mf_fit.hpp"
#include "synthetic.hpp"

namespace motomu::identification {
namespace {

using test_support::finiteDifferenceJacobian;
using test_support::rearTyrePath;
using test_support::slipGrid;
using test_support::syntheticFrictionData;

MfTyre truthTyre() {
  MfTyre t = MfTyre::fromFile(rearTyrePath());
  t.lmux = 0.7;
  t.lkx = 1.15;
  t.pex1 = 0.1;
  return t;
}

const std::vector<double> kLoads = {800.0, 1600.0, 2400.0};

/// Every parameter at once (the full catalogue), at nominal and awkward points: kappa = 0,
/// both signs, far past the peak, camber, pressure, backward speed, mu data with weights.
TEST(MfResiduals, JacobianMatchesFiniteDifferencesForEveryParameter) {
  MfTyre base =
      MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/MagicFormula61_Parameters.tir");
  FitData d;
  d.source = "awkward";
  d.target = FitTarget::kFriction;
  const double kappas[] = {-1.0, -0.3, -0.05, 0.0, 1e-4, 0.08, 0.4, 2.0};
  for (double fz : {1500.0, 4000.0, 7000.0}) {
    for (double k : kappas) {
      FitPoint p;
      p.fz = fz;
      p.kappa = k;
      p.gamma = 0.05;
      p.pressure = fz > 3000 ? 2.6e5 : 0.0;
      p.vx = k == -0.05 ? -5.0 : 20.0;
      p.value = 0.3;
      p.weight = fz / 4000.0;
      d.points.push_back(p);
    }
  }
  std::vector<MfParameter> all;
  Eigen::VectorXd x(kMfParameterCount);
  for (int k = 0; k < kMfParameterCount; ++k) {
    all.push_back(static_cast<MfParameter>(k));
    x(k) = parameterValue(base, all.back());
  }
  x(static_cast<int>(MfParameter::kPhx1)) = 0.002;  // a non-zero shift
  x(static_cast<int>(MfParameter::kPvx1)) = 0.01;
  const MfResiduals problem(base, d, all);
  Eigen::VectorXd r;
  Eigen::MatrixXd j;
  problem.evaluate(x, r, &j);
  Eigen::VectorXd r_plain;
  problem.evaluate(x, r_plain, nullptr);
  EXPECT_LT((r - r_plain).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::MatrixXd fd = finiteDifferenceJacobian(problem, x);
  for (int c = 0; c < j.cols(); ++c) {
    for (int i = 0; i < j.rows(); ++i) {
      const double scale = std::max(1.0, fd.col(c).cwiseAbs().maxCoeff());
      EXPECT_NEAR(j(i, c), fd(i, c), 2e-6 * scale)
          << info(all[c]).name << " point " << i << " kappa " << d.points[i].kappa;
    }
  }
}

TEST(MfFit, RecoversKnownParametersExactlyWithoutNoise) {
  const MfTyre truth = truthTyre();
  const FitData d = syntheticFrictionData(truth, kLoads, slipGrid(-0.3, 0.3, 41), 0.0, 1);
  MfFitOptions o;
  o.parameters = {"LMUX", "LKX", "PEX1"};
  const MfFitResult r = fitMagicFormula(MfTyre::fromFile(rearTyrePath()), d, o);
  ASSERT_EQ(r.parameters.size(), 3u);
  EXPECT_NEAR(r.parameters[0].value, 0.7, 1e-8);
  EXPECT_NEAR(r.parameters[1].value, 1.15, 1e-7);
  EXPECT_NEAR(r.parameters[2].value, 0.1, 1e-7);
  EXPECT_LT(r.rmse, 1e-9);
  EXPECT_EQ(r.points, 123);
  EXPECT_NEAR(r.tyre.lmux, 0.7, 1e-8);
}

/// Gauss-Newton t-intervals cover the truth in about 95 % of the seeds.
TEST(MfFit, NinetyFivePercentIntervalsCoverTheTruthOverSeeds) {
  const MfTyre truth = truthTyre();
  const MfTyre base = MfTyre::fromFile(rearTyrePath());
  MfFitOptions o;
  o.parameters = {"LMUX", "LKX", "PEX1"};
  o.starts = 1;
  const double truth_values[] = {0.7, 1.15, 0.1};
  const int seeds = 200;
  int covered[3] = {0, 0, 0};
  double mean_value[3] = {0, 0, 0};
  for (int s = 0; s < seeds; ++s) {
    const FitData d =
        syntheticFrictionData(truth, kLoads, slipGrid(-0.25, 0.25, 21), 0.02, 1000 + s);
    const MfFitResult r = fitMagicFormula(base, d, o);
    for (int k = 0; k < 3; ++k) {
      const FittedParameter& p = r.parameters[k];
      covered[k] += p.ci95_lower <= truth_values[k] && truth_values[k] <= p.ci95_upper;
      mean_value[k] += p.value / seeds;
    }
  }
  int total = 0;
  for (int k = 0; k < 3; ++k) {
    std::printf(
        "[ coverage ] %s: %d / %d intervals cover the truth, mean estimate %.5f (truth %g)\n",
        o.parameters[k].c_str(), covered[k], seeds, mean_value[k], truth_values[k]);
    total += covered[k];
    EXPECT_GE(covered[k], 0.90 * seeds) << o.parameters[k];
    EXPECT_LE(covered[k], 0.99 * seeds) << o.parameters[k];
    EXPECT_NEAR(mean_value[k], truth_values[k], 0.02 * std::abs(truth_values[k]) + 0.005)
        << o.parameters[k];
  }
  EXPECT_GE(total, 0.92 * 3 * seeds);
  EXPECT_LE(total, 0.975 * 3 * seeds);
}

TEST(MfFit, HuberResistsOutliersWhereSquaredLossIsPulledAway) {
  const MfTyre truth = truthTyre();
  FitData d = syntheticFrictionData(truth, kLoads, slipGrid(-0.3, 0.3, 41), 0.01, 7);
  // 10 % outliers near and past the peak at half the true value (a wet patch, a bump).
  int outliers = 0;
  for (std::size_t i = 0; i < d.points.size(); i += 5) {
    if (std::abs(d.points[i].kappa) < 0.1) continue;
    d.points[i].value *= 0.5;
    ++outliers;
  }
  ASSERT_GE(outliers, 10);
  MfFitOptions o;
  o.parameters = {"LMUX", "LKX"};
  const MfTyre base = MfTyre::fromFile(rearTyrePath());
  const MfFitResult squared = fitMagicFormula(base, d, o);
  o.loss = LossFunction::kHuber;
  const MfFitResult huber = fitMagicFormula(base, d, o);
  EXPECT_GT(std::abs(squared.parameters[0].value - 0.7), 0.03);
  EXPECT_LT(std::abs(huber.parameters[0].value - 0.7), 0.01);
  EXPECT_LT(std::abs(huber.parameters[1].value - 1.15), 0.05);
  EXPECT_GT(huber.huber_delta, 0.005);
  EXPECT_LT(huber.huber_delta, 0.03);
}

TEST(MfFit, GlobalStagesAndNloptLocalAlgorithmsFindTheSameOptimum) {
  const MfTyre truth = truthTyre();
  const FitData d = syntheticFrictionData(truth, kLoads, slipGrid(-0.3, 0.3, 31), 0.005, 3);
  const MfTyre base = MfTyre::fromFile(rearTyrePath());
  MfFitOptions o;
  o.parameters = {"LMUX", "LKX", "PEX1", "PCX1"};
  const MfFitResult lm = fitMagicFormula(base, d, o);
  for (GlobalAlgorithm g : {GlobalAlgorithm::kCrs2, GlobalAlgorithm::kMlsl}) {
    MfFitOptions og = o;
    og.global = g;
    const MfFitResult r = fitMagicFormula(base, d, og);
    EXPECT_NE(r.algorithm.find(toString(g)), std::string::npos);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(r.parameters[k].value, lm.parameters[k].value, 1e-6) << toString(g);
  }
  for (LocalAlgorithm a : {LocalAlgorithm::kSlsqp, LocalAlgorithm::kLbfgs, LocalAlgorithm::kMma}) {
    MfFitOptions ol = o;
    ol.local = a;
    ol.max_iterations = 500;
    const MfFitResult r = fitMagicFormula(base, d, ol);
    EXPECT_LT(r.cost, lm.cost * (1 + 1e-4) + 1e-12) << toString(a) << " " << r.status;
    EXPECT_NEAR(r.parameters[0].value, lm.parameters[0].value, 2e-3) << toString(a);
  }
}

TEST(MfFit, CorrelationMatrixAndWarnings) {
  const MfTyre truth = truthTyre();
  const FitData d = syntheticFrictionData(truth, kLoads, slipGrid(-0.3, 0.3, 31), 0.01, 5);
  MfFitOptions o;
  o.parameters = {"LMUX", "PDX1", "PDX2"};  // LMUX and PDX1 only as a product at F'z0: flagged
  o.min_eigenvalue_ratio = 0.0;             // (rank test off to see the warning)
  o.bounds["PDX1"] = {0.5, 3.0};
  EXPECT_THROW(
      {
        MfFitOptions strict = o;
        strict.min_eigenvalue_ratio = 1e-10;
        fitMagicFormula(MfTyre::fromFile(rearTyrePath()), d, strict);
      },
      InputError);
  MfFitOptions two;
  two.parameters = {"LMUX", "LKX"};
  const MfFitResult r = fitMagicFormula(MfTyre::fromFile(rearTyrePath()), d, two);
  EXPECT_NEAR(r.correlation(0, 0), 1.0, 1e-12);
  EXPECT_NEAR(r.correlation(0, 1), r.correlation(1, 0), 1e-12);
  EXPECT_LT(std::abs(r.correlation(0, 1)), 0.95);
}

/// The error names the parameter and why.
void expectNotIdentifiable(const FitData& d, std::vector<std::string> params,
                           const std::string& key, const std::string& why) {
  MfFitOptions o;
  o.parameters = std::move(params);
  try {
    fitMagicFormula(MfTyre::fromFile(rearTyrePath()), d, o);
    ADD_FAILURE() << "expected InputError for " << key;
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not identifiable"), std::string::npos) << e.what();
  }
}

TEST(MfFitIdentifiability, LoadDependentCoefficientFromOneLoad) {
  const FitData d = syntheticFrictionData(truthTyre(), {1600.0}, slipGrid(-0.3, 0.3, 41), 0.01, 1);
  expectNotIdentifiable(d, {"LMUX", "PDX2"}, "PDX2", "load-dependent");
  expectNotIdentifiable(d, {"PKX2"}, "PKX2", "load-dependent");
  const FitData two =
      syntheticFrictionData(truthTyre(), {1000.0, 2000.0}, slipGrid(-0.3, 0.3, 41), 0.01, 1);
  expectNotIdentifiable(two, {"PEX3"}, "PEX3", ">= 3 loads");
}

TEST(MfFitIdentifiability, StiffnessWithoutSmallSlipPoints) {
  // Only points past the peak: |kappa| from 0.15 to 0.3.
  std::vector<double> slips = slipGrid(0.15, 0.3, 10);
  for (double k : slipGrid(-0.3, -0.15, 10)) slips.push_back(k);
  const FitData d = syntheticFrictionData(truthTyre(), kLoads, slips, 0.01, 1);
  expectNotIdentifiable(d, {"LMUX", "LKX"}, "LKX", "small slip");
  expectNotIdentifiable(d, {"PHX1"}, "PHX1", "small slip");
}

TEST(MfFitIdentifiability, PeakFactorWithoutPointsNearThePeak) {
  const FitData d = syntheticFrictionData(truthTyre(), kLoads, slipGrid(-0.01, 0.01, 21), 0.001, 1);
  expectNotIdentifiable(d, {"LMUX", "LKX"}, "LMUX", "near or past the peak");
  expectNotIdentifiable(d, {"PCX1"}, "PCX1", "near or past the peak");
}

TEST(MfFitIdentifiability, SignDependentCurvatureFromOneSign) {
  const FitData d = syntheticFrictionData(truthTyre(), kLoads, slipGrid(0.0, 0.3, 31), 0.01, 1);
  expectNotIdentifiable(d, {"PEX4"}, "PEX4", "each slip sign");
}

TEST(MfFitIdentifiability, RankErrorNamesBothParameters) {
  const FitData d = syntheticFrictionData(truthTyre(), kLoads, slipGrid(-0.3, 0.3, 31), 0.01, 1);
  MfFitOptions o;
  o.parameters = {"PCX1", "LCX"};  // C_x = PCX1 LCX: only the product enters
  try {
    fitMagicFormula(MfTyre::fromFile(rearTyrePath()), d, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_TRUE(e.key() == "PCX1" || e.key() == "LCX") << w;
    EXPECT_NE(w.find("PCX1"), std::string::npos) << w;
    EXPECT_NE(w.find("LCX"), std::string::npos) << w;
    EXPECT_NE(w.find("cannot separate"), std::string::npos) << w;
  }
}

TEST(MfFitIdentifiability, PressureAndCamberTerms) {
  const FitData d = syntheticFrictionData(truthTyre(), kLoads, slipGrid(-0.3, 0.3, 31), 0.01, 1);
  // The rear tyre file is MF 6.1 without NOMPRES: pressure does not enter.
  expectNotIdentifiable(d, {"PPX1"}, "PPX1", "NOMPRES");
  expectNotIdentifiable(d, {"PDX3"}, "PDX3", "camber");
  const MfTyre mf52 =
      MfTyre::fromFile(std::string(MOTOMU_SHARED_TYRES_DIR) + "/MagicFormula52_Parameters.tir");
  MfFitOptions o;
  o.parameters = {"PPX3"};
  try {
    fitMagicFormula(mf52, d, o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "PPX3");
    EXPECT_NE(std::string(e.what()).find("MF 5.2"), std::string::npos) << e.what();
  }
}

TEST(MfFitOptions, BadOptionsNameTheKey) {
  const auto key = [](MfFitOptions o) {
    try {
      o.validate();
    } catch (const InputError& e) {
      return e.key();
    }
    return std::string("(no error)");
  };
  MfFitOptions o;
  EXPECT_EQ(key(o), "parameters");
  o.parameters = {"LMUX", "LQX"};
  EXPECT_EQ(key(o), "parameters LQX");
  o.parameters = {"LMUX", "lmux"};
  EXPECT_EQ(key(o), "parameters lmux");
  o.parameters = {"LMUX"};
  o.bounds["LMUX"] = {1.5, 0.2};
  EXPECT_EQ(key(o), "bounds LMUX");
  o.bounds = {{"LKX", {0.5, 2.0}}};
  EXPECT_EQ(key(o), "bounds LKX");
  o.bounds = {{"LMUX", {0.2, 1.5}}};
  EXPECT_EQ(key(o), "(no error)");
  o.starts = 0;
  EXPECT_EQ(key(o), "starts");
}

TEST(MfFit, TooFewPoints) {
  const FitData d = syntheticFrictionData(truthTyre(), {1600.0}, {0.05, 0.1}, 0.0, 1);
  MfFitOptions o;
  o.parameters = {"LMUX", "LKX"};
  EXPECT_THROW(fitMagicFormula(MfTyre::fromFile(rearTyrePath()), d, o), InputError);
}

TEST(StudentT, QuantilesMatchTables) {
  EXPECT_NEAR(studentTQuantile(0.975, 1), 12.706204736, 1e-6);
  EXPECT_NEAR(studentTQuantile(0.975, 10), 2.228138852, 1e-8);
  EXPECT_NEAR(studentTQuantile(0.975, 120), 1.979930405, 1e-8);
  EXPECT_NEAR(studentTQuantile(0.975, 100000), 1.959986, 1e-5);
  EXPECT_THROW(studentTQuantile(0.4, 3), std::invalid_argument);
}

}  // namespace
}  // namespace motomu::identification

/// @file test_bike_simplified_fit.cpp
/// The simplified MF fitted at construction over the bike's load-slip grid: the grid's physics
/// (pitch balance, slips on the MF), the fit on the sport tourer close to the shipped file
/// fitted over paper_sawtooth, determinism, the process cache, and `model: {simplified_mf:
/// fit}` in the estimator model reader (with and without a fitter, replaced files).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "cli_runner.hpp"
#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/identification/bike_simplified_fit.hpp"

namespace motomu::identification {
namespace {

std::string data(const std::string& relative) {
  return std::string(MOTOMU_DATA_DIR) + "/" + relative;
}

struct Files {
  BikeParameters sport = BikeParameters::fromYamlFile(data("data/bikes/sport_tourer.yaml"));
  BikeParameters touring = BikeParameters::fromYamlFile(data("data/bikes/touring.yaml"));
  MfTyre front = MfTyre::fromFile(data("data/tyres/front_120_70_ZR17.tir"));
  MfTyre rear = MfTyre::fromFile(data("data/tyres/rear_180_55_ZR17.tir"));
};

/// The shipped fitted file (motomu fit --simplified over paper_sawtooth, own tyres).
EstimatorModel shippedFile() {
  const std::string config = data("benchmarks/estimators/mhe-fitted.yaml");
  return EstimatorModel::fromConfig(ConfigMap(loadYamlFile(config), config).map("model"));
}

SimplifiedMfFitRequest request(const Files& f, const BikeParameters& bike, bool same) {
  SimplifiedMfFitRequest r;
  r.bike = bike;
  r.front = f.front;
  r.rear = f.rear;
  r.same_tyres = same;
  return r;
}

TEST(BikeSlipPoints, LieOnThePitchBalanceAndTheFullMf) {
  const Files f;
  const BikeParameters& b = f.sport;
  const BikeSlipGridOptions grid;
  const double mg = b.mass * b.gravity, f_roll = b.rolling_resistance * mg;
  for (int wheel = 1; wheel <= 2; ++wheel) {
    const std::vector<VisitedPoint> points = bikeSlipPoints(b, f.front, f.rear, wheel, grid);
    // Every ramp point of both ramps: the excited ramp and the free-rolling one.
    ASSERT_EQ(points.size(), 2u * grid.lambda_points * grid.ramp_points) << wheel;
    int excited = 0;
    for (const VisitedPoint& p : points) {
      MfTyre t = wheel == 1 ? f.front : f.rear;
      t.lmux = p.lambda_mux;
      const double fx = pureLongitudinalForce<double>(t, p.fz, p.kappa, 0.0, 10.0).fx;
      const double mu = std::abs(fx) / p.fz;
      // Excited: the pitch balance F_z1 (p - mu_1 h) = m g b + F_roll h (braking, F_x1 < 0),
      // F_z2 (p - mu_2 h) = m g a - F_roll h (driving, F_x2 > 0).
      const double rhs = wheel == 1 ? mg * b.cg_to_rear + f_roll * b.cg_height
                                    : mg * b.cgToFront() - f_roll * b.cg_height;
      const bool sign = wheel == 1 ? fx < 0 : fx > 0;
      if (sign && std::abs(p.fz * (b.wheelbase - mu * b.cg_height) - rhs) < 1e-6 * rhs) {
        ++excited;
        // At most e of the tyre's peak and the wheelie/stoppie cap.
        EXPECT_LE(mu, grid.excitation * peakFriction(t, p.fz) + 1e-9);
        EXPECT_LE(
            mu,
            grid.wheelie_margin * (wheel == 1 ? b.cgToFront() : b.cg_to_rear) / b.cg_height + 1e-9);
        EXPECT_TRUE(wheel == 1 ? p.kappa < 0 : p.kappa > 0) << p.kappa;
        continue;
      }
      // Else free rolling while the other wheel i is excited: F_xj = -I_j a_x / r_j^2 with
      // a_x = (F_xi - F_roll) / m, F_zi = m g - F_zj and mu_i from i's pitch balance.
      const double fz_i = mg - p.fz;
      const double rhs_i = wheel == 2 ? mg * b.cg_to_rear + f_roll * b.cg_height
                                      : mg * b.cgToFront() - f_roll * b.cg_height;
      const double mu_i = (b.wheelbase - rhs_i / fz_i) / b.cg_height;
      EXPECT_GT(mu_i, 0.0) << wheel << " " << p.fz;
      const double ax = ((wheel == 2 ? -mu_i : mu_i) * fz_i - f_roll) / b.mass;
      const double inertia = wheel == 1 ? b.inertia_front : b.inertia_rear;
      const double radius = wheel == 1 ? b.radius_front : b.radius_rear;
      EXPECT_NEAR(fx, -inertia * ax / (radius * radius), 1e-6) << wheel << " " << p.fz;
      EXPECT_GE(fx * p.kappa, 0.0) << p.fz;  // on the branch through kappa = 0
    }
    EXPECT_EQ(excited, grid.lambda_points * grid.ramp_points) << wheel;
  }
  EXPECT_THROW(bikeSlipPoints(b, f.front, f.rear, 3), std::invalid_argument);
  BikeSlipGridOptions bad;
  bad.excitation = 1.0;
  EXPECT_THROW(bikeSlipPoints(b, f.front, f.rear, 1, bad), std::invalid_argument);
}

/// The fit over the sport tourer's grid (no simulation) lands close to the shipped file fitted
/// over the simulated paper_sawtooth: the same coefficients within a fraction of a percent in
/// the slip stiffness and the same force within a few thousandths of F_z over the grid.
TEST(BikeSimplifiedFit, ReproducesTheShippedFileOnTheSportTourer) {
  const Files f;
  const EstimatorModel file = shippedFile();
  const BikeSimplifiedFit fit = fitSimplifiedMfForBike(request(f, f.sport, false));
  ASSERT_EQ(fit.results.size(), 2u);
  const double mu_ref = bikeReferenceFriction(f.sport, f.front, f.rear);
  for (int w = 0; w < 2; ++w) {
    const SimplifiedMf& g = w == 0 ? fit.outcome.front : fit.outcome.rear;
    const SimplifiedMf& s = w == 0 ? file.front : file.rear;
    EXPECT_LT(fit.results[w].rms_after, 0.5 * fit.results[w].rms_before) << w;
    EXPECT_EQ(g.c, s.c) << w;  // not fitted: PCX1 LCX in both
    EXPECT_NEAR(g.kx1 / s.kx1, 1.0, 0.005) << w << ": kx1 " << g.kx1 << " vs " << s.kx1;
    double sse = 0.0, max = 0.0;
    const std::vector<VisitedPoint> points = bikeSlipPoints(f.sport, f.front, f.rear, w + 1);
    for (const VisitedPoint& p : points) {
      const double mu = p.lambda_mux * mu_ref;
      const double e = std::abs(g.fx(p.fz, p.kappa, mu) - s.fx(p.fz, p.kappa, mu)) / p.fz;
      sse += e * e;
      max = std::max(max, e);
    }
    EXPECT_LT(std::sqrt(sse / points.size()), 0.002) << w;
    EXPECT_LT(max, 0.006) << w;
  }
  // Deterministic: a second fit is bit-identical.
  const BikeSimplifiedFit again = fitSimplifiedMfForBike(request(f, f.sport, false));
  EXPECT_EQ(again.outcome.front.kx1, fit.outcome.front.kx1);
  EXPECT_EQ(again.outcome.rear.e_drive, fit.outcome.rear.e_drive);
  EXPECT_EQ(again.outcome.front.e_brake, fit.outcome.front.e_brake);
}

TEST(BikeSimplifiedFit, SameTyresFitsOneCurveToBothWheels) {
  const Files f;
  const BikeSimplifiedFit one = fitSimplifiedMfForBike(request(f, f.sport, true));
  ASSERT_EQ(one.results.size(), 1u);
  EXPECT_EQ(one.outcome.front.kx1, one.outcome.rear.kx1);
  EXPECT_EQ(one.outcome.front.e_brake, one.outcome.rear.e_brake);
  EXPECT_EQ(one.results[0].points,
            static_cast<int>(bikeSlipPoints(f.sport, f.front, f.rear, 1).size() +
                             bikeSlipPoints(f.sport, f.front, f.rear, 2).size()));
}

TEST(BikeSimplifiedFit, CachesPerBikeAndTyres) {
  const Files f;
  const SimplifiedMfFitter fitter = cachedSimplifiedMfFitter();
  const int before = cachedSimplifiedMfFits();
  const SimplifiedMfFitOutcome a = fitter(request(f, f.touring, false));
  const SimplifiedMfFitOutcome b = fitter(request(f, f.touring, false));
  EXPECT_EQ(cachedSimplifiedMfFits(), before + 1);  // the second one from the cache
  EXPECT_EQ(a.front.kx1, b.front.kx1);
  // Another tyre (a changed coefficient) is another fit.
  SimplifiedMfFitRequest other = request(f, f.touring, false);
  other.rear.lkx = 0.9;
  const SimplifiedMfFitOutcome c = fitter(other);
  EXPECT_EQ(cachedSimplifiedMfFits(), before + 2);
  EXPECT_NE(c.rear.kx1, a.rear.kx1);
  // The front's points (loads from the rear's peak, not its slip stiffness) are unchanged.
  EXPECT_EQ(c.front.kx1, a.front.kx1);
}

// ------------------------------------------------------------------ the estimator model key

EstimatorModel modelFrom(const std::string& yaml, const ModelFiles& replace = {},
                         const SimplifiedMfFitter& fitter = cachedSimplifiedMfFitter()) {
  const std::filesystem::path dir = test_support::testDir();
  const std::string path = (dir / "model.yaml").string();
  std::ofstream(path) << yaml;
  return EstimatorModel::fromConfig(ConfigMap(loadYamlFile(path), path), "", replace, fitter);
}

TEST(SimplifiedMfFitKey, FitsAtConstruction) {
  const Files f;
  const EstimatorModel m = modelFrom("simplified_mf: fit\nsame_tyres: false\n");
  EXPECT_EQ(m.simplified_source, SimplifiedMfSource::kFit);
  EXPECT_FALSE(m.same_tyres);
  const BikeSimplifiedFit direct = fitSimplifiedMfForBike(request(f, f.sport, false));
  EXPECT_EQ(m.front.kx1, direct.outcome.front.kx1);
  EXPECT_EQ(m.rear.e_drive, direct.outcome.rear.e_drive);
  EXPECT_NE(m.describe().find("fitted at construction"), std::string::npos) << m.describe();
  EXPECT_NE(m.describe().find("front_120_70_ZR17.tir"), std::string::npos) << m.describe();
  // same_tyres (default true): one curve on both wheels.
  const EstimatorModel one = modelFrom("simplified_mf: fit\n");
  EXPECT_TRUE(one.same_tyres);
  EXPECT_EQ(one.front.kx1, one.rear.kx1);
  // The bike of the model is the one fitted over: another bike, other coefficients.
  const EstimatorModel touring = modelFrom(
      "simplified_mf: fit\nsame_tyres: false\nbike: " + data("data/bikes/touring.yaml") + "\n");
  EXPECT_EQ(touring.bike.name, "touring");
  EXPECT_NE(touring.front.kx1, m.front.kx1);
}

TEST(SimplifiedMfFitKey, RejectsBadUse) {
  const auto expectError = [](const std::string& yaml, const std::string& key,
                              const std::string& words, const SimplifiedMfFitter& fitter) {
    try {
      modelFrom(yaml, {}, fitter);
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const InputError& e) {
      EXPECT_EQ(e.key(), key) << e.what();
      EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
      EXPECT_NE(e.file().find("model.yaml"), std::string::npos) << e.what();
      EXPECT_EQ(e.line(), 1) << e.what();
    }
  };
  const SimplifiedMfFitter fitter = cachedSimplifiedMfFitter();
  expectError("simplified_mf: fitted\n", "simplified_mf", "'fit'", fitter);
  expectError("simplified_mf: [fit]\n", "simplified_mf", "'fit'", fitter);
  expectError("simplified_mf: fit\n", "simplified_mf", "setSimplifiedMfFitter", nullptr);
  expectError("simplified_mf: fit\nsimplified_mf_file: " +
                  data("data/tyres/simplified_sport_tourer.yaml") + "\n",
              "simplified_mf", "not allowed with simplified_mf_file", fitter);
}

TEST(SimplifiedMfFitKey, ReplacedFilesRefitAFittedFileModel) {
  const Files f;
  const std::string file_model =
      "simplified_mf_file: " + data("data/tyres/simplified_sport_tourer.yaml") + "\n";
  const EstimatorModel kept = modelFrom(file_model);
  EXPECT_EQ(kept.simplified_source, SimplifiedMfSource::kFile);
  EXPECT_NE(kept.describe().find("simplified_sport_tourer.yaml"), std::string::npos);
  ModelFiles touring;
  touring.bike = data("data/bikes/touring.yaml");
  const EstimatorModel refit = modelFrom(file_model, touring);
  EXPECT_EQ(refit.simplified_source, SimplifiedMfSource::kFit);
  EXPECT_TRUE(refit.fit_replaced_file);
  EXPECT_FALSE(refit.same_tyres);  // the file's
  EXPECT_EQ(refit.bike.name, "touring");
  EXPECT_EQ(refit.front.kx1,
            fitSimplifiedMfForBike(request(f, f.touring, false)).outcome.front.kx1);
  EXPECT_NE(refit.describe().find("instead of the config's simplified_mf_file"), std::string::npos)
      << refit.describe();
  // A replaced tyre on a rule model: the rule on that tyre (the config's bike kept).
  ModelFiles tyre;
  tyre.rear_tyre = data("data/tyres/front_120_70_ZR17.tir");
  const EstimatorModel swapped = modelFrom("same_tyres: true\n", tyre);
  EXPECT_EQ(swapped.simplified_source, SimplifiedMfSource::kRule);
  EXPECT_EQ(swapped.bike.name, "sport-tourer");
  EXPECT_EQ(swapped.rear.fz0, SimplifiedMf::fromTyre(f.front).fz0);  // FNOMIN 1100 N
  EXPECT_NE(swapped.rear.fz0, SimplifiedMf::fromTyre(f.rear).fz0);   // FNOMIN 1600 N
  // A replaced file that does not exist names the file.
  ModelFiles missing;
  missing.front_tyre = "/nonexistent/front.tir";
  try {
    modelFrom("same_tyres: false\n", missing);
    ADD_FAILURE() << "a missing tyre file accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/front.tir");
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace motomu::identification

/// @file simplified_fit_construction.cpp
/// Offline experiment: the simplified MF fitted at construction (`simplified_mf: fit`,
/// identification::fitSimplifiedMfForBike over the bike's load-slip grid) against the shipped
/// file fitted over a simulated scenario (data/tyres/simplified_sport_tourer.yaml, `motomu fit
/// --simplified --scenario paper_sawtooth.yaml --tyres own`), docs/identification.md
/// ("Fitted at construction").
///
/// Printed: the coefficients of both and their differences; the friction-coefficient
/// difference |F_x,grid - F_x,file| / F_z and each one's mismatch to the full MF over the grid
/// points and over the visited points of paper_sawtooth (e = 0.8, the points the file was
/// fitted to, every 10th sample); the same for variants of the grid (excitation, lambda range,
/// points per ramp); on the touring bike (paper_sawtooth_touring's visited points) the
/// mismatch of the rule, the sport tourer's file and the touring bike's own grid fit.
///
///   experiment_simplified_fit_construction
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/core/data_dir.hpp"
#include "motomu/estimation/estimator_model.hpp"
#include "motomu/identification/bike_simplified_fit.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"

namespace {

using namespace motomu;
namespace id = motomu::identification;

struct Mismatch {
  double rms = 0.0, max = 0.0;
};

/// |F_x,a - F_x,b| / F_z over the points (both simplified MFs at mu_max = lambda mu_ref).
Mismatch between(const SimplifiedMf& a, const SimplifiedMf& b,
                 const std::vector<id::VisitedPoint>& points, double mu_ref) {
  Mismatch m;
  for (const id::VisitedPoint& p : points) {
    const double mu = p.lambda_mux * mu_ref;
    const double e = std::abs(a.fx(p.fz, p.kappa, mu) - b.fx(p.fz, p.kappa, mu)) / p.fz;
    m.rms += e * e;
    m.max = std::max(m.max, e);
  }
  m.rms = std::sqrt(m.rms / std::max<std::size_t>(1, points.size()));
  return m;
}

/// |F_x,simplified - F_x0| / F_z over the points (the fit's own error measure).
Mismatch toFull(const SimplifiedMf& s, const MfTyre& tyre,
                const std::vector<id::VisitedPoint>& points, double mu_ref) {
  Mismatch m;
  for (const id::SimplifiedTarget& t : id::simplifiedTargets({{"", tyre, mu_ref, points}})) {
    const double e = std::abs(s.fx(t.fz, t.kappa, t.mu_max) - t.fx_full) / t.fz;
    m.rms += e * e;
    m.max = std::max(m.max, e);
  }
  m.rms = std::sqrt(m.rms / std::max<std::size_t>(1, points.size()));
  return m;
}

void printCoefficients(const char* what, const SimplifiedMf& s) {
  std::printf("  %-22s c %.4f  e_drive %+.4f  e_brake %+.4f  kx1 %.4f  kx2 %+.4f  kx3 %+.4f\n",
              what, s.c, s.e_drive, s.e_brake, s.kx1, s.kx2, s.kx3);
}

EstimatorModel shippedFile() {
  const std::string config = dataPath("benchmarks/estimators/mhe-fitted.yaml");
  return EstimatorModel::fromConfig(ConfigMap(loadYamlFile(config), config).map("model"));
}

struct Visited {
  std::vector<id::VisitedPoint> front, rear;
  double mu_ref = 1.0;
};

Visited visited(const std::string& scenario) {
  const Scenario sc = Scenario::fromYamlFile(dataPath(scenario));
  const SimulationResult sim = simulateTruth(sc);
  return {id::visitedPoints(sim.log.truth, 1, 10), id::visitedPoints(sim.log.truth, 2, 10),
          sim.mu_reference};
}

}  // namespace

int main() {
  const BikeParameters sport =
      BikeParameters::fromYamlFile(dataPath("data/bikes/sport_tourer.yaml"));
  const BikeParameters touring = BikeParameters::fromYamlFile(dataPath("data/bikes/touring.yaml"));
  const MfTyre front = MfTyre::fromFile(dataPath("data/tyres/front_120_70_ZR17.tir"));
  const MfTyre rear = MfTyre::fromFile(dataPath("data/tyres/rear_180_55_ZR17.tir"));
  const EstimatorModel file = shippedFile();
  const Visited sawtooth = visited("benchmarks/scenarios/paper_sawtooth.yaml");
  const double mu_ref = id::bikeReferenceFriction(sport, front, rear);
  std::printf("mu_ref: grid %.5f, paper_sawtooth simulation %.5f\n", mu_ref, sawtooth.mu_ref);

  SimplifiedMfFitRequest request;
  request.bike = sport;
  request.front = front;
  request.rear = rear;
  request.same_tyres = false;

  struct Variant {
    std::string name;
    id::BikeSlipGridOptions grid;
  };
  std::vector<Variant> variants;
  variants.push_back({"default", {}});
  for (double e : {0.6, 0.7, 0.9, 0.95}) {
    id::BikeSlipGridOptions g;
    g.excitation = e;
    char name[32];
    std::snprintf(name, sizeof name, "excitation %.2f", e);
    variants.push_back({name, g});
  }
  {
    id::BikeSlipGridOptions g;
    g.lambda_min = 0.4;
    variants.push_back({"lambda 0.4-1.0", g});
    g.lambda_min = 1.0;
    g.lambda_points = 1;
    variants.push_back({"lambda 1.0 only", g});
    g = {};
    g.lambda_max = 1.2;
    g.lambda_points = 11;
    variants.push_back({"lambda 0.2-1.2", g});
    g = {};
    g.ramp_points = 20;
    variants.push_back({"20 points per ramp", g});
    g.ramp_points = 80;
    variants.push_back({"80 points per ramp", g});
  }
  for (const Variant& v : variants) {
    const id::BikeSimplifiedFit fit = id::fitSimplifiedMfForBike(request, v.grid);
    const std::vector<id::VisitedPoint> gf = id::bikeSlipPoints(sport, front, rear, 1, v.grid);
    const std::vector<id::VisitedPoint> gr = id::bikeSlipPoints(sport, front, rear, 2, v.grid);
    std::printf("\n%s: %zu front, %zu rear grid points; %s\n", v.name.c_str(), gf.size(), gr.size(),
                fit.outcome.summary.c_str());
    printCoefficients("front, grid fit", fit.outcome.front);
    printCoefficients("front, shipped file", file.front);
    printCoefficients("rear, grid fit", fit.outcome.rear);
    printCoefficients("rear, shipped file", file.rear);
    std::printf("  kx1 difference: front %+.2f %%, rear %+.2f %%\n",
                100.0 * (fit.outcome.front.kx1 / file.front.kx1 - 1.0),
                100.0 * (fit.outcome.rear.kx1 / file.rear.kx1 - 1.0));
    for (int w = 0; w < 2; ++w) {
      const SimplifiedMf& g = w == 0 ? fit.outcome.front : fit.outcome.rear;
      const SimplifiedMf& f = w == 0 ? file.front : file.rear;
      const MfTyre& tyre = w == 0 ? front : rear;
      const std::vector<id::VisitedPoint>& grid_points = w == 0 ? gf : gr;
      const std::vector<id::VisitedPoint>& vis = w == 0 ? sawtooth.front : sawtooth.rear;
      const Mismatch d_grid = between(g, f, grid_points, mu_ref);
      const Mismatch d_vis = between(g, f, vis, sawtooth.mu_ref);
      const Mismatch g_full = toFull(g, tyre, vis, sawtooth.mu_ref);
      const Mismatch f_full = toFull(f, tyre, vis, sawtooth.mu_ref);
      std::printf(
          "  %s: |grid fit - file|/Fz rms %.4f max %.4f over the grid, rms %.4f max %.4f over "
          "paper_sawtooth's points; vs the full MF there: grid fit rms %.4f max %.4f, file rms "
          "%.4f max %.4f\n",
          w == 0 ? "front" : "rear", d_grid.rms, d_grid.max, d_vis.rms, d_vis.max, g_full.rms,
          g_full.max, f_full.rms, f_full.max);
    }
  }

  // The touring bike: the rule, the sport tourer's file and the touring bike's own grid fit
  // against the full MF over paper_sawtooth_touring's visited points.
  const Visited tour = visited("benchmarks/scenarios/paper_sawtooth_touring.yaml");
  request.bike = touring;
  const id::BikeSimplifiedFit own = id::fitSimplifiedMfForBike(request);
  SimplifiedMfOptions rule_options;
  const SimplifiedMf rule_front = SimplifiedMf::fromTyre(front, rule_options);
  const SimplifiedMf rule_rear = SimplifiedMf::fromTyre(rear, rule_options);
  std::printf("\ntouring bike (paper_sawtooth_touring's points, mu_ref %.5f): %s\n", tour.mu_ref,
              own.outcome.summary.c_str());
  printCoefficients("front, touring fit", own.outcome.front);
  printCoefficients("rear, touring fit", own.outcome.rear);
  for (int w = 0; w < 2; ++w) {
    const MfTyre& tyre = w == 0 ? front : rear;
    const std::vector<id::VisitedPoint>& vis = w == 0 ? tour.front : tour.rear;
    const Mismatch r = toFull(w == 0 ? rule_front : rule_rear, tyre, vis, tour.mu_ref);
    const Mismatch f = toFull(w == 0 ? file.front : file.rear, tyre, vis, tour.mu_ref);
    const Mismatch o =
        toFull(w == 0 ? own.outcome.front : own.outcome.rear, tyre, vis, tour.mu_ref);
    std::printf(
        "  %s vs the full MF: rule rms %.4f max %.4f; sport-tourer file rms %.4f max %.4f; "
        "touring grid fit rms %.4f max %.4f\n",
        w == 0 ? "front" : "rear", r.rms, r.max, f.rms, f.max, o.rms, o.max);
  }
  return 0;
}

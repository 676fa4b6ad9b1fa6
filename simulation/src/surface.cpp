/// @file surface.cpp
/// Surfaces, their mu-vs-water-height relation and the surface road (surface.hpp).
#include "motomu/simulation/surface.hpp"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace motomu {

double SurfaceFriction::lambdaAt(double water_mm) const {
  const double h = std::max(water_mm, 0.0);
  return mu_wet + (mu_dry - mu_wet) * std::exp(-h / water_scale_mm);
}

void SurfaceFriction::validate() const {
  if (!(mu_dry >= 1e-3 && mu_dry <= 3.0)) {
    throw std::invalid_argument("mu_dry must be in [0.001, 3]");
  }
  if (!(mu_wet >= 1e-3 && mu_wet <= mu_dry)) {
    throw std::invalid_argument("mu_wet must be in [0.001, mu_dry]");
  }
  if (!(water_scale_mm > 0.0 && water_scale_mm <= 100.0)) {
    throw std::invalid_argument("water_scale_mm must be in (0, 100]");
  }
}

std::map<std::string, SurfaceFriction> builtinSurfaces() {
  return {
      {"asphalt", {1.0, 0.6, 0.1}},     {"concrete", {0.95, 0.65, 0.15}},
      {"cobblestone", {0.8, 0.4, 0.1}}, {"rough_concrete", {1.0, 0.85, 0.2}},
      {"oil", {0.35, 0.3, 0.1}},        {"sand", {0.45, 0.4, 0.1}},
      {"ice", {0.15, 0.08, 0.1}},
  };
}

SurfaceRoad::SurfaceRoad(std::vector<RoadSegment> segments,
                         std::map<std::string, SurfaceFriction> surfaces)
    : segments_(std::move(segments)), surfaces_(std::move(surfaces)) {
  for (const auto& [name, f] : surfaces_) {
    try {
      f.validate();
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("surface " + name + ": " + e.what());
    }
  }
  for (std::size_t i = 0; i < segments_.size(); ++i) {
    RoadSegment& s = segments_[i];
    const std::string where = "road segment " + std::to_string(i) + ": ";
    if (i == 0 && s.t != 0.0)
      throw std::invalid_argument(where + "the first segment must start at t = 0");
    if (i > 0 && !(s.t > segments_[i - 1].t)) {
      throw std::invalid_argument(where + "segment times must strictly increase");
    }
    if (!std::isfinite(s.t)) throw std::invalid_argument(where + "t must be finite");
    if (!(s.water_mm >= 0.0 && s.water_mm <= 100.0)) {
      throw std::invalid_argument(where + "water_mm must be in [0, 100]");
    }
    const auto it = surfaces_.find(s.surface);
    if (it == surfaces_.end()) {
      std::string known;
      for (const auto& kv : surfaces_) known += (known.empty() ? "" : ", ") + kv.first;
      throw std::invalid_argument(where + "unknown surface '" + s.surface + "' (known: " + known +
                                  ")");
    }
    s.lambda_mux = it->second.lambdaAt(s.water_mm);
  }
}

const RoadSegment& SurfaceRoad::segmentAt(double t) const {
  if (segments_.empty()) throw std::logic_error("SurfaceRoad::segmentAt on an empty road");
  std::size_t k = 0;
  while (k + 1 < segments_.size() && segments_[k + 1].t <= t) ++k;
  return segments_[k];
}

std::vector<FrictionStep> SurfaceRoad::frictionSchedule() const {
  std::vector<FrictionStep> steps;
  double last = 1.0;  // the schedule's value before its first entry
  for (const RoadSegment& s : segments_) {
    if (s.lambda_mux != last || steps.empty()) steps.push_back({s.t, s.lambda_mux});
    last = s.lambda_mux;
  }
  return steps;
}

}  // namespace motomu

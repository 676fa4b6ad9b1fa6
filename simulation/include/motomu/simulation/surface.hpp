#pragma once
/// @file surface.hpp
/// Roads with surfaces and water: segments in time, each with a surface and a water height,
/// mapped to the road friction factor lambda_mux by a mu-vs-water-height relation per surface.
/// The water height is what a wetness sensor can see; the surface's grip is what the tyres
/// feel. Surfaces such as oil or sand are slippery and dry to the sensor; a rough wet surface
/// is wet to the sensor and still grippy. Defaults and their basis: docs/plant.md.

#include <map>
#include <string>
#include <vector>

#include "motomu/simulation/plant.hpp"

namespace motomu {

/// Grip of one surface over the water film height h (mm):
///   lambda_mux(h) = mu_wet + (mu_dry - mu_wet) exp(-h / water_scale_mm)
/// (steep over the first tenths of a mm, then flat at mu_wet; an assumption shaped after the
/// measured trend, see docs/plant.md).
struct SurfaceFriction {
  double mu_dry = 1.0;          ///< lambda_mux of the dry surface, -
  double mu_wet = 0.6;          ///< lambda_mux under a thick water film, -
  double water_scale_mm = 0.1;  ///< h at which 1 - 1/e of the wet loss has happened, mm
  /// lambda_mux at water height h (mm, >= 0).
  double lambdaAt(double water_mm) const;
  /// @throws std::invalid_argument unless 1e-3 <= mu_wet <= mu_dry <= 3 and water_scale_mm > 0.
  void validate() const;
};

/// The built-in surfaces (asphalt, concrete, cobblestone, rough_concrete (wet but grippy),
/// oil, sand (slippery, no water: dry to a wetness sensor), ice); a scenario may add or
/// replace entries (`road: {surfaces: {NAME: {mu_dry, mu_wet, water_scale_mm}}}`).
std::map<std::string, SurfaceFriction> builtinSurfaces();

/// One road segment, from t until the next segment's t.
struct RoadSegment {
  double t = 0.0;           ///< s, start
  std::string surface;      ///< a name in the surface table
  double water_mm = 0.0;    ///< water film height, mm (what a wetness sensor sees)
  double lambda_mux = 0.0;  ///< the segment's friction factor (from the surface table)
};

/// The road's surface over time. Empty = no surface road (the friction schedule is explicit).
class SurfaceRoad {
 public:
  SurfaceRoad() = default;
  /// Looks each segment's surface up and sets its lambda_mux.
  /// @throws std::invalid_argument unless the first t is 0, times strictly increase, water
  /// heights are finite and in [0, 100] mm and every surface is in `surfaces` (named).
  SurfaceRoad(std::vector<RoadSegment> segments, std::map<std::string, SurfaceFriction> surfaces);

  bool empty() const { return segments_.empty(); }
  const std::vector<RoadSegment>& segments() const { return segments_; }
  const std::map<std::string, SurfaceFriction>& surfaces() const { return surfaces_; }
  /// The segment in force at t (the first before t = 0).
  const RoadSegment& segmentAt(double t) const;
  double waterAt(double t) const { return segmentAt(t).water_mm; }
  /// The friction schedule the plant runs on: one step per segment whose lambda_mux differs.
  std::vector<FrictionStep> frictionSchedule() const;

 private:
  std::vector<RoadSegment> segments_;
  std::map<std::string, SurfaceFriction> surfaces_;
};

}  // namespace motomu

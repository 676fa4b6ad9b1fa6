#pragma once
/// @file road.hpp
/// The road's grade over time: what the plant feels (gravity along the road) and what the
/// accelerometer sees. Flat (grade 0) unless given; a flat road leaves every plant and sensor
/// computation exactly as without a road (bit-identical results). See docs/sensors.md.

#include <vector>

namespace motomu {

/// One point of the grade profile.
struct GradePoint {
  double t = 0.0;        ///< s
  double percent = 0.0;  ///< grade in percent, 100 tan(theta); > 0 uphill
};

/// Grade theta(t) piecewise linear in percent between the points, constant before the first
/// and after the last; theta = atan(percent / 100). Empty = flat.
class RoadProfile {
 public:
  RoadProfile() = default;
  /// Throws std::invalid_argument unless times are finite, >= 0 and strictly increasing and
  /// every grade is finite and within +-kMaxPercent.
  explicit RoadProfile(std::vector<GradePoint> points);

  /// True when every point is 0 % (or there are none): the plant and sensors take their flat
  /// code paths.
  bool flat() const { return flat_; }
  /// Grade in percent at t.
  double percentAt(double t) const;
  /// Grade angle theta(t) = atan(percent(t) / 100), rad.
  double angleAt(double t) const;
  const std::vector<GradePoint>& points() const { return points_; }

  static constexpr double kMaxPercent = 30.0;  ///< steeper than any public road (~17 deg)

 private:
  std::vector<GradePoint> points_;
  bool flat_ = true;
};

}  // namespace motomu

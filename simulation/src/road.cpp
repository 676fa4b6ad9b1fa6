/// @file road.cpp
#include "motomu/simulation/road.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace motomu {

RoadProfile::RoadProfile(std::vector<GradePoint> points) : points_(std::move(points)) {
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const GradePoint& p = points_[i];
    const std::string where = "road.grade[" + std::to_string(i) + "]";
    std::ostringstream msg;
    if (!(std::isfinite(p.t) && p.t >= 0)) {
      msg << where << ".t: expected a time >= 0 s, got " << p.t;
      throw std::invalid_argument(msg.str());
    }
    if (i > 0 && !(p.t > points_[i - 1].t)) {
      msg << where << ".t: expected a time after the previous entry's (strictly increasing), got "
          << p.t;
      throw std::invalid_argument(msg.str());
    }
    if (!(std::isfinite(p.percent) && std::abs(p.percent) <= kMaxPercent)) {
      msg << where << ".percent: expected a grade within +-" << kMaxPercent << " %, got "
          << p.percent;
      throw std::invalid_argument(msg.str());
    }
    if (p.percent != 0.0) flat_ = false;
  }
}

double RoadProfile::percentAt(double t) const {
  if (points_.empty()) return 0.0;
  if (t <= points_.front().t) return points_.front().percent;
  for (std::size_t i = 1; i < points_.size(); ++i) {
    if (t < points_[i].t) {
      const GradePoint &a = points_[i - 1], &b = points_[i];
      const double w = (t - a.t) / (b.t - a.t);
      return a.percent + w * (b.percent - a.percent);
    }
  }
  return points_.back().percent;
}

double RoadProfile::angleAt(double t) const { return std::atan(percentAt(t) / 100.0); }

}  // namespace motomu

#pragma once
/// @file statistics.hpp
/// The sample statistics every room reports with (one definition each): the median, the
/// quantile and the largest value of a set of numbers. The harness's summary.json, the
/// wetness evaluation and the micro benchmarks all use these.

#include <optional>
#include <vector>

namespace motomu {

/// Median of the values: with x_(1) <= ... <= x_(n) sorted,
///   median = x_((n+1)/2)                        (n odd)
///   median = (x_(n/2) + x_(n/2+1)) / 2          (n even: the mean of the two middle values)
/// the same as quantile(values, 0.5). nullopt if empty.
std::optional<double> median(std::vector<double> values);

/// Sample quantile by linear interpolation between order statistics (Hyndman & Fan type 7,
/// R's and NumPy's default): with x_(0) <= ... <= x_(n-1) sorted, h = q (n - 1), i = floor(h),
/// f = h - i,
///   Q(q) = x_(i) (1 - f) + x_(i+1) f            (x_(i) itself when f = 0 or i = n - 1)
/// so Q(0) is the smallest value, Q(1) the largest and Q(0.5) the median. nullopt if empty.
/// @throws std::invalid_argument for q outside [0, 1] (NaN included).
std::optional<double> quantile(std::vector<double> values, double q);

/// Largest value; nullopt if empty.
std::optional<double> maxOf(const std::vector<double>& values);

}  // namespace motomu

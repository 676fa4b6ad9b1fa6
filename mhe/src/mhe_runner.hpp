#pragma once
/// @file mhe_runner.hpp
/// What MheEstimator (mhe_estimator.cpp) holds: the runner of one mu model, stiffness count and
/// error set behind MheEstimator::Impl, made by makeRunner (mhe_runner_impl.hpp, instantiated
/// in mhe_runner_*.cpp).
#include <memory>

#include "motomu/mhe/mhe.hpp"
#include "motomu/mhe/motorcycle_model.hpp"

namespace motomu::mhe {

struct MheEstimator::Impl {
  virtual ~Impl() = default;
  virtual Estimate update(const Sample& s) = 0;
  virtual void inform(double prior_mean, double prior_sigma) = 0;
  MheStatistics stats;
};

namespace detail {
/// The runner for the mu model (RW: random walk, else constant), the error set E and
/// o.slip_stiffness.count() stiffness scales.
template <bool RW, MheErrors E>
std::unique_ptr<MheEstimator::Impl> makeRunner(const EstimatorModel& model, const MheOptions& o);
}  // namespace detail

}  // namespace motomu::mhe

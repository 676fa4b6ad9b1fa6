/// @file mhe_estimator.cpp
/// MheEstimator: picks the runner for the options (mhe_runner.hpp) and times its updates.
#include <chrono>
#include <memory>

#include "mhe_runner.hpp"
#include "motomu/mhe/mhe.hpp"

namespace motomu::mhe {

namespace {
template <bool RW>
std::unique_ptr<MheEstimator::Impl> makeRunner(const EstimatorModel& model, const MheOptions& o) {
  return o.estimatesAnyError() ? detail::makeRunner<RW, MheErrors::kAll>(model, o)
                               : detail::makeRunner<RW, MheErrors::kNone>(model, o);
}
}  // namespace

MheEstimator::MheEstimator(const EstimatorModel& model, const MheOptions& options)
    : options_(options) {
  options_.validate();
  if (options_.mu_model == MuModel::kRandomWalk) {
    impl_ = makeRunner<true>(model, options_);
  } else {
    impl_ = makeRunner<false>(model, options_);
  }
}

MheEstimator::~MheEstimator() = default;

Estimate MheEstimator::update(const Sample& sample) {
  const auto t0 = std::chrono::steady_clock::now();
  Estimate e = impl_->update(sample);
  e.update_us =
      std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return e;
}

void MheEstimator::inform(double t, double prior_mean, double prior_sigma) {
  checkPrior(t, prior_mean, prior_sigma);
  impl_->inform(prior_mean, prior_sigma);
}

const MheStatistics& MheEstimator::statistics() const { return impl_->stats; }

}  // namespace motomu::mhe

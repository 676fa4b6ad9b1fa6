#pragma once
/// @file default_model.hpp
/// The estimator models the tests build again and again (motomu_test_support): the shipped
/// bike (data/bikes, the sport tourer) with the shipped tyres' simplified MFs.
#include "motomu/estimation/estimator_model.hpp"

namespace motomu::test_support {

/// The default model, `simplified_mf: {}`: the rear tyre's simplified MF on both wheels
/// (same_tyres, as the paper presumes). Built once per process.
const EstimatorModel& defaultModel();

/// `{simplified_mf: {}, same_tyres: false}`: each wheel its own tyre's simplified MF (the
/// plant's tyres, as the MHE and two-timescale tests use). Built once per process.
const EstimatorModel& perWheelModel();

}  // namespace motomu::test_support

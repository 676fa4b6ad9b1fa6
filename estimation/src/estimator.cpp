/// @file estimator.cpp
#include "motomu/estimation/estimator.hpp"

namespace motomu {

const char* toString(EstimateStatus s) {
  switch (s) {
    case EstimateStatus::kOk:
      return "ok";
    case EstimateStatus::kGated:
      return "gated";
    case EstimateStatus::kHold:
      return "hold";
    case EstimateStatus::kMissing:
      return "missing";
    case EstimateStatus::kFailed:
      return "failed";
    case EstimateStatus::kTimeout:
      return "timeout";
  }
  return "unknown";
}

}  // namespace motomu

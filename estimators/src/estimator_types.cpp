/// @file estimator_types.cpp
#include "motomu/estimators/estimator_types.hpp"

#include <map>
#include <stdexcept>
#include <utility>

#include "motomu/estimators/registry.hpp"

namespace motomu {
namespace {

struct TypeText {
  const char* description;
  bool wrapper;
};

/// One line per type registered in estimatorRegistry() (registry.cpp).
const std::map<std::string, TypeText>& typeTexts() {
  static const std::map<std::string, TypeText> texts = {
      {"ekf-paper",
       {"the switching EKF of Klinger et al.: single-wheel structures for driving and front "
        "braking with a hand-over rule (docs/ekf.md)",
        false}},
      {"ekf", {"one four-state joint EKF over every phase (docs/ekf.md)", false}},
      {"mhe",
       {"moving-horizon estimation: a window of the last MHE intervals solved by Ipopt at the "
        "MHE rate (docs/mhe.md)",
        false}},
      {"full-information",
       {"offline reference, not real-time: the MHE's problem over every interval since the "
        "start, up to a long window (docs/information.md)",
        false}},
      {"aligned",
       {"wrapper: multi-rate, delayed measurements put at the time they describe before an "
        "inner estimator sees them (keys inner, alignment; docs/sensors.md)",
        true}},
      {"fused",
       {"wrapper: the wetness classifier's road class as a prior on mu_max for an inner "
        "estimator (keys inner, fusion; docs/fusion.md)",
        true}},
      {"two-timescale",
       {"wrapper: a fast mu_max estimator with slow unknowns (slip stiffness, ...) learnt from "
        "a long window at a low rate (keys fast, model, slow, adopt; docs/two_timescale.md)",
        true}},
  };
  return texts;
}

}  // namespace

std::vector<EstimatorTypeInfo> estimatorTypes() {
  const EstimatorRegistry& registry = estimatorRegistry();
  std::vector<EstimatorTypeInfo> out;
  for (const std::string& type : registry.types()) {
    const auto it = typeTexts().find(type);
    if (it == typeTexts().end()) {
      throw std::logic_error("estimator type '" + type +
                             "' is registered but has no description (estimator_types.cpp)");
    }
    EstimatorTypeInfo info;
    info.type = type;
    info.description = it->second.description;
    info.wrapper = it->second.wrapper;
    info.numeric_options = registry.numericOptions(type);
    out.push_back(std::move(info));
  }
  return out;
}

}  // namespace motomu

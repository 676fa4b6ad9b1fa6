/// @file option_table.cpp
/// The range message of an option table and the reader's error (option_table.hpp,
/// option_reader.hpp).
#include "motomu/core/option_table.hpp"

#include <sstream>

#include "motomu/core/option_reader.hpp"

namespace motomu {

OptionViolation outOfRange(const NumericOption& spec, double value) {
  std::ostringstream msg;
  msg << "value " << value << " out of range [" << spec.min << ", " << spec.max << "]";
  return {spec.key, msg.str()};
}

void failOption(const ConfigMap& map, const OptionViolation& v) { map.fail(v.key, v.what); }

}  // namespace motomu

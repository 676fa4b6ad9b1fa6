#pragma once
/// @file option_reader.hpp
/// Reading options from a config mapping through their tables (option_table.hpp). Parsing
/// code only: include it from .cpp files, never from a math header.

#include "motomu/core/config.hpp"
#include "motomu/core/option_table.hpp"

namespace motomu {

/// Reads every key of `table` present in `map` into *o, range-checked by the table (InputError
/// naming file, line and key). Absent keys keep the value in *o.
template <class O>
void readOptions(const ConfigMap& map, const OptionTable<O>& table, O* o) {
  for (const OptionField<O>& f : table) {
    if (f.spec.kind == OptionKind::kInteger) {
      f.set(*o, map.integer(f.spec.key, static_cast<int>(f.get(*o)), static_cast<int>(f.spec.min),
                            static_cast<int>(f.spec.max)));
    } else {
      f.set(*o, map.number(f.spec.key, f.get(*o), f.spec.min, f.spec.max));
    }
  }
}

/// An InputError at the violated key of `map` ("FILE:LINE: key 'options.KEY': ...").
[[noreturn]] void failOption(const ConfigMap& map, const OptionViolation& v);

}  // namespace motomu

#pragma once
/// @file option_table.hpp
/// Tables of the numeric keys of an options struct with their valid ranges: one source of
/// truth for the config reader (option_reader.hpp, which rejects a value outside the range,
/// naming file, line and key), for `validate()` of options built in code, and for tools that
/// search the options (a tuner reads the bounds and the scale from here). No YAML here.

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace motomu {

/// How a search should sample a numeric option between its bounds.
enum class OptionScale {
  kLinear,  ///< uniformly in [min, max]
  kLog      ///< uniformly in [log min, log max] (min > 0)
};

/// Whether a numeric option takes any real value or whole numbers only.
enum class OptionKind { kReal, kInteger };

/// One numeric option key with its valid range (inclusive bounds).
struct NumericOption {
  std::string key;  ///< key in the estimator config's `options:` mapping ("ipopt.tol" nested)
  double min = 0.0;
  double max = 0.0;
  OptionScale scale = OptionScale::kLinear;
  OptionKind kind = OptionKind::kReal;
};

/// A numeric field of an options struct O with its range: the field is reached through
/// `real` or `integer` (exactly one is set), so nested fields (o.ipopt.tol) work as well.
template <class O>
struct OptionField {
  NumericOption spec;
  std::function<double&(O&)> real;
  std::function<int&(O&)> integer;

  double get(const O& o) const {
    O& m = const_cast<O&>(o);  // the accessors only return a reference; get() only reads it
    return real ? real(m) : static_cast<double>(integer(m));
  }
  void set(O& o, double v) const {
    if (real) {
      real(o) = v;
    } else {
      integer(o) = static_cast<int>(v);
    }
  }
};

template <class O>
using OptionTable = std::vector<OptionField<O>>;

/// A real field (member or accessor) with its range.
template <class O>
OptionField<O> realOption(const char* key, std::function<double&(O&)> field, double min, double max,
                          OptionScale scale) {
  return {{key, min, max, scale, OptionKind::kReal}, std::move(field), nullptr};
}
template <class O>
OptionField<O> realOption(const char* key, double O::*field, double min, double max,
                          OptionScale scale) {
  return realOption<O>(key,
                       std::function<double&(O&)>([field](O& o) -> double& { return o.*field; }),
                       min, max, scale);
}
/// An integer field (member or accessor) with its range.
template <class O>
OptionField<O> integerOption(const char* key, std::function<int&(O&)> field, int min, int max) {
  return {{key, static_cast<double>(min), static_cast<double>(max), OptionScale::kLinear,
           OptionKind::kInteger},
          nullptr,
          std::move(field)};
}
template <class O>
OptionField<O> integerOption(const char* key, int O::*field, int min, int max) {
  return integerOption<O>(key, std::function<int&(O&)>([field](O& o) -> int& { return o.*field; }),
                          min, max);
}

/// A violated option rule: the key (relative to `options:`) and what was expected.
struct OptionViolation {
  std::string key;
  std::string what;
};

/// "value V out of range [MIN, MAX]" for `spec` (the config reader's wording).
OptionViolation outOfRange(const NumericOption& spec, double value);

/// The first field of `o` outside its range (or NaN) in `table`, with the expected range.
template <class O>
std::optional<OptionViolation> checkRanges(const OptionTable<O>& table, const O& o) {
  for (const OptionField<O>& f : table) {
    const double v = f.get(o);
    if (!(v >= f.spec.min && v <= f.spec.max)) return outOfRange(f.spec, v);
  }
  return std::nullopt;
}

/// The specs of a table, each key prefixed with `prefix` ("ipopt." for a nested table).
template <class O>
std::vector<NumericOption> numericOptions(const OptionTable<O>& table,
                                          const std::string& prefix = "") {
  std::vector<NumericOption> out;
  out.reserve(table.size());
  for (const OptionField<O>& f : table) {
    out.push_back(f.spec);
    out.back().key = prefix + out.back().key;
  }
  return out;
}

}  // namespace motomu

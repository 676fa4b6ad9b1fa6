/// @file module.cpp
/// The Python module `motomu` (docs/python.md): pybind11 bindings over the public headers of
/// the libraries (tyres, simulation, logs, the estimators) and the harness. Conversions only: every number comes from the same C++ code the
/// CLI runs.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "motomu/core/config.hpp"
#include "motomu/core/error.hpp"
#include "motomu/core/option_table.hpp"
#include "motomu/estimation/estimator.hpp"
#include "motomu/estimation/estimator_factory.hpp"
#include "motomu/estimators/estimator_types.hpp"
#include "motomu/estimators/registry.hpp"
#include "motomu/harness/compare.hpp"
#include "motomu/harness/metrics.hpp"
#include "motomu/harness/replay.hpp"
#include "motomu/harness/runner.hpp"
#include "motomu/harness/suite.hpp"
#include "motomu/log/log.hpp"
#include "motomu/log/log_format.hpp"
#include "motomu/simulation/scenario.hpp"
#include "motomu/simulation/simulation.hpp"
#include "motomu/tyre/tyre.hpp"

namespace py = pybind11;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// An estimator returned a non-finite value (a broken contract; never passed on to Python).
class NonFiniteEstimate : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

const char* const kSampleColumns[] = {"t", "T1", "T2", "ax", "omega1", "omega2"};
const char* const kTruthColumns[] = {"vx",     "omega1_true", "omega2_true", "mu_max", "lambda_mux",
                                     "kappa1", "kappa2",      "Fx1",         "Fx2",    "Fz1",
                                     "Fz2",    "mu1",         "mu2"};

constexpr double motomu::Sample::*kSampleMembers[] = {
    &motomu::Sample::t,  &motomu::Sample::T1,     &motomu::Sample::T2,
    &motomu::Sample::ax, &motomu::Sample::omega1, &motomu::Sample::omega2};

double* truthField(motomu::TruthSample& s, int i) {
  double* f[] = {&s.vx,  &s.omega1, &s.omega2, &s.mu_max, &s.lambda_mux, &s.kappa1, &s.kappa2,
                 &s.fx1, &s.fx2,    &s.fz1,    &s.fz2,    &s.mu1,        &s.mu2};
  return f[i];
}

py::array_t<double> newArray(std::size_t n) {
  return py::array_t<double>(static_cast<py::ssize_t>(n));
}

/// The log as a dict of float64 arrays, CSV column names (log.hpp).
py::dict logToDict(const motomu::MeasurementLog& log) {
  py::dict out;
  const std::size_t n = log.samples.size();
  for (int c = 0; c < 6; ++c) {
    auto a = newArray(n);
    double* p = a.mutable_data();
    const auto member = kSampleMembers[c];
    for (std::size_t i = 0; i < n; ++i) p[i] = log.samples[i].*member;
    out[kSampleColumns[c]] = a;
  }
  if (log.hasTruth()) {
    for (int c = 0; c < 13; ++c) {
      auto a = newArray(n);
      double* p = a.mutable_data();
      for (std::size_t i = 0; i < n; ++i) {
        p[i] = *truthField(const_cast<motomu::TruthSample&>(log.truth[i]), c);
      }
      out[kTruthColumns[c]] = a;
    }
  }
  if (!log.conditions.empty()) {
    // The CSV's road-condition columns: NaN on the rows without a report.
    const double nan = std::numeric_limits<double>::quiet_NaN();
    auto k = newArray(n), height = newArray(n), confidence = newArray(n), water = newArray(n);
    double *pk = k.mutable_data(), *ph = height.mutable_data(), *pc = confidence.mutable_data(),
           *pw = water.mutable_data();
    std::fill(pk, pk + n, nan);
    std::fill(ph, ph + n, nan);
    std::fill(pc, pc + n, nan);
    std::fill(pw, pw + n, nan);
    for (const motomu::ConditionSample& c : log.conditions) {
      pk[c.row] = c.wet_class;
      ph[c.row] = c.water_height_mm;
      pc[c.row] = c.wet_confidence;
      pw[c.row] = c.wet_water_probability;
    }
    out["wet_class"] = k;
    out["water_height_mm"] = height;
    out["wet_confidence"] = confidence;
    out["wet_water_probability"] = water;
  }
  return out;
}

Array column(const py::handle& log, const char* name, py::ssize_t* n) {
  py::object obj;
  try {
    obj = log[py::str(name)];
  } catch (py::error_already_set& e) {
    if (!e.matches(PyExc_KeyError) && !e.matches(PyExc_ValueError) &&
        !e.matches(PyExc_IndexError)) {
      throw;
    }
    throw py::key_error(std::string("log has no column '") + name +
                        "' (needs t, T1, T2, ax, omega1, omega2)");
  }
  Array a = Array::ensure(obj);
  if (!a) throw py::value_error(std::string("log column '") + name + "' is not numeric");
  if (a.ndim() != 1) {
    throw py::value_error(std::string("log column '") + name + "' must be one-dimensional, got " +
                          std::to_string(a.ndim()) + " dimensions");
  }
  if (*n >= 0 && a.shape(0) != *n) {
    throw py::value_error(std::string("log column '") + name + "' has " +
                          std::to_string(a.shape(0)) + " values, column 't' has " +
                          std::to_string(*n));
  }
  *n = a.shape(0);
  return a;
}

/// What to read from a mapping of arrays.
enum class TruthColumns { kSkip, kReadWhenComplete };

bool hasColumn(const py::handle& log, const char* name) {
  try {
    py::object value = log[py::str(name)];  // the accessor looks up on conversion
    return true;
  } catch (py::error_already_set&) {
    return false;  // any lookup failure (dict, DataFrame, record array)
  }
}

/// The road-condition columns of a mapping of arrays into `out.conditions`, as readLogCsv
/// reads them (log.hpp): read when wet_class, water_height_mm and wet_confidence are all
/// present; a row with wet_class NaN carries no report; wet_water_probability optional.
/// ValueError naming the column and the row for a value readLogCsv would refuse.
void readConditions(const py::handle& log, py::ssize_t n, motomu::MeasurementLog& out) {
  const char* const names[] = {"wet_class", "water_height_mm", "wet_confidence"};
  for (const char* c : names) {
    if (!hasColumn(log, c)) return;
  }
  const Array k = column(log, names[0], &n), height = column(log, names[1], &n),
              confidence = column(log, names[2], &n);
  std::optional<Array> water;
  if (hasColumn(log, "wet_water_probability")) water = column(log, "wet_water_probability", &n);
  const auto bad = [](const char* name, std::size_t row, const char* expected, double v) {
    throw py::value_error(std::string("log column '") + name + "', row " + std::to_string(row) +
                          ": expected " + expected + ", got " + std::to_string(v));
  };
  for (std::size_t r = 0; r < static_cast<std::size_t>(n); ++r) {
    const double cls = k.data()[r];
    if (std::isnan(cls)) continue;
    if (!(cls >= -1 && cls <= 3 && cls == std::floor(cls))) {
      bad(names[0], r, "-1 (no class), 0 dry, 1 damp, 2 wet or 3 ponding (NaN: no report)", cls);
    }
    motomu::ConditionSample c;
    c.row = r;
    c.wet_class = static_cast<int>(cls);
    c.water_height_mm = height.data()[r];
    c.wet_confidence = confidence.data()[r];
    if (!(c.water_height_mm >= 0.0)) bad(names[1], r, "a number >= 0", c.water_height_mm);
    if (!(c.wet_confidence >= 0.0 && c.wet_confidence <= 1.0)) {
      bad(names[2], r, "a number in [0, 1]", c.wet_confidence);
    }
    if (water) {
      c.wet_water_probability = water->data()[r];
      if (!std::isnan(c.wet_water_probability) &&
          !(c.wet_water_probability >= 0.0 && c.wet_water_probability <= 1.0)) {
        bad("wet_water_probability", r, "a number in [0, 1] or NaN", c.wet_water_probability);
      }
    }
    out.conditions.push_back(c);
  }
}

/// A mapping of arrays (dict, pandas DataFrame, numpy structured array) -> log.
motomu::MeasurementLog dictToLog(const py::handle& log, TruthColumns truth_columns) {
  motomu::MeasurementLog out;
  py::ssize_t n = -1;
  std::vector<Array> cols;
  for (const char* c : kSampleColumns) cols.push_back(column(log, c, &n));
  const std::size_t size = static_cast<std::size_t>(n);
  out.samples.resize(size);
  for (int c = 0; c < 6; ++c) {
    const double* p = cols[static_cast<std::size_t>(c)].data();
    const auto member = kSampleMembers[c];
    for (std::size_t i = 0; i < size; ++i) out.samples[i].*member = p[i];
  }
  readConditions(log, n, out);
  if (truth_columns == TruthColumns::kSkip) return out;
  bool truth = true;
  for (const char* c : kTruthColumns) {
    try {
      py::object value = log[py::str(c)];  // the accessor looks up on conversion
    } catch (py::error_already_set&) {
      truth = false;  // any lookup failure: no truth columns (dict, DataFrame, record array)
      break;
    }
  }
  if (truth) {
    out.truth.resize(size);
    for (int c = 0; c < 13; ++c) {
      Array a = column(log, kTruthColumns[c], &n);
      const double* p = a.data();
      for (std::size_t i = 0; i < size; ++i) *truthField(out.truth[i], c) = p[i];
    }
  }
  return out;
}

motomu::MeasurementLog loadLog(const py::object& log, const std::optional<std::string>& format) {
  if (py::isinstance<py::str>(log) || py::hasattr(log, "__fspath__")) {
    const std::string path = py::str(py::module_::import("os").attr("fspath")(log));
    py::gil_scoped_release release;
    if (format) return motomu::importLog(path, motomu::LogFormat::fromYamlFile(*format));
    return motomu::readLogCsv(path);
  }
  if (format) throw py::value_error("format= applies to a log file path, not to arrays");
  return dictToLog(log, TruthColumns::kSkip);
}

std::string fsPath(const py::object& p) {
  return py::str(py::module_::import("os").attr("fspath")(p));
}

/// Ctrl-C for a harness run that holds no GIL (run_suite, compare): the harness asks
/// function() every few ms in the calling thread (never in a worker); it takes the GIL back
/// briefly and runs the signal handlers. A handler's exception (KeyboardInterrupt) stops the
/// run (harness::RunCancelled) and is kept for rethrow(), raised after the cleanup.
class SignalCheck {
 public:
  motomu::harness::CancelFunction function() {
    return [this]() {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() == 0) return false;
      raised_.emplace();  // fetches (and clears) the handler's exception
      return true;
    };
  }
  /// The handler's exception; with the GIL held, after RunCancelled.
  [[noreturn]] void rethrow() const {
    if (raised_) throw *raised_;
    throw std::runtime_error("run cancelled");
  }

 private:
  std::optional<py::error_already_set> raised_;
};

// ---------------------------------------------------------------------------------- Estimator

/// The file name of a config given as a Python mapping (Estimator.from_dict) in its errors.
constexpr const char* kDictConfig = "<dict>";

/// Runs `build` (a config of `file` being built); for a config from a mapping (kDictConfig) its
/// InputErrors lose the line: yaml-cpp gives a node made in code the mark of line 1, which no
/// line of the mapping is. Errors of other files (a model file it names) keep theirs.
template <class Build>
auto withDictLines(const std::string& file, Build&& build) {
  try {
    return build();
  } catch (const motomu::InputError& e) {
    if (file != kDictConfig || e.file() != kDictConfig || e.line() == 0) throw;
    const std::string prefix = motomu::InputError::format(e.file(), e.line(), e.key(), "");
    const std::string what = std::string(e.what()).substr(prefix.size());
    throw motomu::InputError(e.file(), 0, e.key(), what);
  }
}

struct PyEstimator {
  std::unique_ptr<motomu::Estimator> estimator;
  std::string display_name;
  std::string config_path;  ///< the config file, or "<dict>" for from_dict
  YAML::Node config;        ///< the config as read at construction (fresh() builds from it)
  std::vector<motomu::EstimatorModel> models;  ///< every model built, each distinct one once
  motomu::ModelFiles replace;                  ///< the model files given (for fresh())

  /// A new estimator of the same config in its initial state (run() replays on one; reset()):
  /// built from the config as read at construction, so a file edited since changes nothing.
  std::unique_ptr<motomu::Estimator> fresh() const {
    motomu::BuildContext context;
    context.replace = replace;
    return withDictLines(config_path, [&] {
      return motomu::estimatorRegistry().build(motomu::ConfigMap(YAML::Clone(config), config_path),
                                               context);
    });
  }

  /// Builds `config` (the name `file` in its errors); `replace` as `motomu estimate
  /// --bike/--front-tyre/--rear-tyre`.
  static PyEstimator fromNode(const YAML::Node& config, const std::string& file,
                              const motomu::ModelFiles& replace) {
    // The copy for fresh() first (a build may add nodes); the first build reads the node as
    // loaded, whose marks are the file's lines (YAML::Clone drops them: a config error there
    // would name line 1). fresh() builds what built once, so its errors can only be another
    // file's (a model file changed since), with that file's own lines.
    PyEstimator e;
    e.config = YAML::Clone(config);
    motomu::harness::LoadedEstimator loaded = withDictLines(
        file, [&] { return motomu::harness::loadEstimatorConfig(config, file, replace); });
    e.replace = replace;
    e.estimator = std::move(loaded.estimator);
    e.display_name = std::move(loaded.name);
    e.config_path = std::move(loaded.config_path);
    e.models = std::move(loaded.models);
    return e;
  }

  /// Builds the config file `path`.
  static PyEstimator fromConfig(const std::string& path, const motomu::ModelFiles& replace = {}) {
    return fromNode(motomu::loadYamlFile(path), path, replace);
  }
};

/// A Python value of an estimator config as a YAML node, as the YAML reader would have made it
/// from a file: mappings (str keys), lists and tuples, str, bool, int, float (NaN and the
/// infinities as .nan, .inf, -.inf), None (null) and path-likes (their path). InputError (file
/// "<dict>", line 0, the key path) for anything else.
YAML::Node yamlFromPython(const py::handle& value, const std::string& key) {
  const auto fail = [&key](const std::string& what) {
    throw motomu::InputError(kDictConfig, 0, key, what);
  };
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (PyBool_Check(value.ptr())) return YAML::Node(value.ptr() == Py_True ? "true" : "false");
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (PyFloat_Check(value.ptr())) {
    const double v = value.cast<double>();
    if (std::isnan(v)) return YAML::Node(".nan");
    if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
    return YAML::Node(py::repr(value).cast<std::string>());  // shortest round-trip text
  }
  if (PyIndex_Check(value.ptr())) {  // int, numpy integers
    return YAML::Node(
        py::str(py::module_::import("operator").attr("index")(value)).cast<std::string>());
  }
  if (py::isinstance(value, py::module_::import("numbers").attr("Real"))) {  // numpy floats
    return yamlFromPython(py::float_(py::reinterpret_borrow<py::object>(value)), key);
  }
  if (py::hasattr(value, "__fspath__")) {
    return YAML::Node(fsPath(py::reinterpret_borrow<py::object>(value)));
  }
  if (py::isinstance(value, py::module_::import("collections.abc").attr("Mapping"))) {
    YAML::Node map(YAML::NodeType::Map);
    for (const py::handle& k : py::iter(value)) {
      if (!py::isinstance<py::str>(k)) {
        fail("expected str keys, got " + py::repr(k).cast<std::string>() + " (a " +
             py::str(py::type::of(k).attr("__name__")).cast<std::string>() + ")");
      }
      const std::string name = k.cast<std::string>();
      map[name] = yamlFromPython(value[k], key.empty() ? name : key + "." + name);
    }
    return map;
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (const py::handle& item : py::iter(value)) {
      seq.push_back(yamlFromPython(item, key + "[" + std::to_string(i++) + "]"));
    }
    return seq;
  }
  throw motomu::InputError(kDictConfig, 0, key,
                           "expected a mapping, list, str, number, bool or None, got a " +
                               py::str(py::type::of(value).attr("__name__")).cast<std::string>());
}

/// The registered estimator types with their descriptions and numeric options, from the
/// registry and the option tables the config readers check: the text of the Estimator
/// docstrings (help(motomu.Estimator)). Options every table type has (same range) are listed
/// once, after the types.
std::string estimatorTypesDoc() {
  const std::vector<motomu::EstimatorTypeInfo> types = motomu::estimatorTypes();
  const auto describe = [](const motomu::NumericOption& o) {
    char range[96];
    std::snprintf(range, sizeof range, " [%g, %g]", o.min, o.max);
    return o.key + range + (o.scale == motomu::OptionScale::kLog ? " log" : "") +
           (o.kind == motomu::OptionKind::kInteger ? " int" : "");
  };
  const auto wrap = [](const std::vector<std::string>& items, const std::string& indent) {
    std::string out, line = indent;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string item = items[i] + (i + 1 < items.size() ? "," : "");
      if (line.size() > indent.size() && line.size() + 1 + item.size() > 88) {
        out += line + "\n";
        line = indent;
      }
      line += (line.size() > indent.size() ? " " : "") + item;
    }
    return out + line + "\n";
  };
  // The options shared by every type with a table, with the same range.
  std::vector<const motomu::EstimatorTypeInfo*> table_types;
  for (const motomu::EstimatorTypeInfo& t : types) {
    if (!t.wrapper) table_types.push_back(&t);
  }
  std::vector<std::string> common;
  if (!table_types.empty()) {
    for (const motomu::NumericOption& o : table_types.front()->numeric_options) {
      const std::string d = describe(o);
      bool everywhere = true;
      for (const motomu::EstimatorTypeInfo* t : table_types) {
        bool found = false;
        for (const motomu::NumericOption& p : t->numeric_options) found |= describe(p) == d;
        everywhere &= found;
      }
      if (everywhere) common.push_back(d);
    }
  }
  std::string out =
      "Estimator types (estimator_types()). Numeric `options:` keys with their valid ranges,\n"
      "from the tables the config reader checks ([min, max] inclusive; log: searched on a log\n"
      "scale; int: whole numbers; estimator_options(type) gives them as data):\n";
  for (const motomu::EstimatorTypeInfo& t : types) {
    out += "  " + t.type + ": " + t.description + "\n";
    if (t.wrapper) {
      out += "      (its own blocks around inner configs: no numeric option table)\n";
      continue;
    }
    std::vector<std::string> own;
    for (const motomu::NumericOption& o : t.numeric_options) {
      const std::string d = describe(o);
      if (std::find(common.begin(), common.end(), d) == common.end()) own.push_back(d);
    }
    out += wrap(own, "      ");
  }
  if (!common.empty()) {
    std::string list;
    for (std::size_t i = 0; i < table_types.size(); ++i) {
      list += (i ? ", " : "") + table_types[i]->type;
    }
    out += "  and every one of " + list + ":\n" + wrap(common, "      ");
  }
  return out;
}

/// The bike=, front_tyre=, rear_tyre= arguments (path-like or None) as ModelFiles.
motomu::ModelFiles modelFiles(const py::object& bike, const py::object& front_tyre,
                              const py::object& rear_tyre) {
  motomu::ModelFiles f;
  if (!bike.is_none()) f.bike = py::str(py::module_::import("os").attr("fspath")(bike));
  if (!front_tyre.is_none())
    f.front_tyre = py::str(py::module_::import("os").attr("fspath")(front_tyre));
  if (!rear_tyre.is_none())
    f.rear_tyre = py::str(py::module_::import("os").attr("fspath")(rear_tyre));
  return f;
}

/// One model as a dict: what `motomu estimate` prints in its model line.
py::dict modelDict(const motomu::EstimatorModel& m) {
  py::dict d;
  d["bike"] = m.bike.name;
  d["bike_file"] = m.bike_file;
  d["front_tyre"] = m.front_tyre_file;
  d["rear_tyre"] = m.rear_tyre_file;
  d["same_tyres"] = m.same_tyres;
  d["simplified_mf"] = motomu::toString(m.simplified_source);
  d["simplified_mf_file"] = m.simplified_mf_file;
  d["fit_summary"] = m.fit_summary;
  d["description"] = m.describe();
  return d;
}

void checkFinite(const motomu::Estimate& e, const PyEstimator& est) {
  const double values[] = {e.mu_max, e.mu_sigma, e.vx, e.omega1, e.omega2};
  const char* names[] = {"mu_max", "mu_sigma", "vx", "omega1", "omega2"};
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(values[i])) {
      throw NonFiniteEstimate("estimator '" + est.display_name + "' returned " + names[i] + " = " +
                              std::to_string(values[i]) + " at t = " + std::to_string(e.t) +
                              " s (status " + motomu::toString(e.status) + ")");
    }
  }
}

/// The plausible inputs of F_x0, as `motomu tyre` checks them (docs/tyre_models.md): a load in
/// [0, 10 LFZO FNOMIN], |kappa| <= 10, |gamma| <= 1.5 rad, |vx| <= 1000 m/s, p = 0 or in
/// [1e4, 1e7] Pa; NaN is outside every range. ValueError naming the argument otherwise.
void requireTyreInputs(const motomu::MfTyre& t, double fz, double kappa, double gamma, double vx,
                       double p) {
  const double fz_max = 10.0 * t.fnomin * t.lfzo;
  const auto fail = [](const char* what, double v) {
    throw py::value_error(std::string(what) + ", got " + std::to_string(v));
  };
  if (!(fz >= 0 && fz <= fz_max))
    fail(("fz: expected a load in [0, " + std::to_string(fz_max) + "] N").c_str(), fz);
  if (!(std::abs(kappa) <= 10)) fail("kappa: expected a slip in [-10, 10]", kappa);
  if (!(std::abs(gamma) <= 1.5)) fail("gamma: expected a camber in [-1.5, 1.5] rad", gamma);
  if (!(std::abs(vx) <= 1000)) fail("vx: expected a speed in [-1000, 1000] m/s", vx);
  if (!(p == 0 || (p >= 1e4 && p <= 1e7))) fail("p: expected 0 or a pressure in [1e4, 1e7] Pa", p);
}

/// Calls a py::vectorize'd function; arrays that cannot be broadcast raise ValueError (as
/// numpy does), not RuntimeError.
template <class F>
py::object broadcastOrValueError(F&& call) {
  try {
    return py::object(call());
  } catch (const py::error_already_set&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw py::value_error(e.what());
  }
}

constexpr int kStatusWidth = 7;  // longest status word ("missing", "timeout")

/// Replays `log` on a fresh estimator of `est`'s config (every run starts from the config's
/// initial state; the state update() continues is not touched). Signals (Ctrl-C) are checked
/// every kSignalCheck samples with the GIL taken back briefly: KeyboardInterrupt within
/// milliseconds, not when the loop ends.
py::dict runEstimator(PyEstimator& est, const motomu::MeasurementLog& log,
                      const std::string& log_file) {
  constexpr std::size_t kSignalCheck = 1000;
  const std::unique_ptr<motomu::Estimator> estimator = est.fresh();
  // As `motomu estimate` (harness::replayLog): a fused estimator is fed the road-condition
  // reports on their rows, and a log without any is refused (InputError, key wet_class), never
  // run unfused.
  motomu::harness::requireRoadConditions(*estimator, log, log_file);
  const std::size_t n = log.samples.size();
  auto t = newArray(n), mu = newArray(n), sigma = newArray(n), vx = newArray(n), w1 = newArray(n),
       w2 = newArray(n), us = newArray(n);
  py::array_t<int> iterations(static_cast<py::ssize_t>(n));
  py::array status = py::module_::import("numpy").attr("zeros")(
      static_cast<py::ssize_t>(n), "<U" + std::to_string(kStatusWidth));
  double *pt = t.mutable_data(), *pmu = mu.mutable_data(), *ps = sigma.mutable_data(),
         *pvx = vx.mutable_data(), *pw1 = w1.mutable_data(), *pw2 = w2.mutable_data(),
         *pus = us.mutable_data();
  int* pit = iterations.mutable_data();
  auto* pst = static_cast<char32_t*>(status.mutable_data());
  {
    py::gil_scoped_release release;
    motomu::harness::replayLog(*estimator, log, [&](std::size_t i, const motomu::Estimate& e) {
      checkFinite(e, est);
      pt[i] = e.t;
      pmu[i] = e.mu_max;
      ps[i] = e.mu_sigma;
      pvx[i] = e.vx;
      pw1[i] = e.omega1;
      pw2[i] = e.omega2;
      pus[i] = e.update_us;
      pit[i] = e.iterations;
      const char* word = motomu::toString(e.status);
      for (int c = 0; c < kStatusWidth && word[c]; ++c) pst[i * kStatusWidth + c] = word[c];
      if (i % kSignalCheck == kSignalCheck - 1) {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      }
    });
  }
  py::dict out;
  out["t"] = t;
  out["mu_max"] = mu;
  out["mu_sigma"] = sigma;
  out["vx"] = vx;
  out["omega1"] = w1;
  out["omega2"] = w2;
  out["status"] = status;
  out["update_us"] = us;
  out["iterations"] = iterations;
  return out;
}

// ---------------------------------------------------------------------------------- Scenario

struct PySimulation {
  motomu::SimulationResult result;
};

py::list frictionSteps(const motomu::Scenario& sc) {
  py::list out;
  for (const auto& f : sc.friction) {
    py::dict d;
    d["t"] = f.t;
    d["lambda_mux"] = f.lambda_mux;
    out.append(d);
  }
  return out;
}

/// Friction step instants as the harness scores them (runner.cpp scenarioInfo): schedule
/// entries with 0 < t <= duration that change lambda_mux (1 before the first entry).
std::vector<double> stepTimes(const motomu::Scenario& sc) {
  std::vector<double> out;
  double lambda = 1.0;
  for (const auto& f : sc.friction) {
    if (f.t <= 0.0) {
      lambda = f.lambda_mux;
      continue;
    }
    if (f.t > sc.duration) break;
    if (f.lambda_mux == lambda) continue;
    out.push_back(f.t);
    lambda = f.lambda_mux;
  }
  return out;
}

motomu::Scenario prepareScenario(motomu::Scenario sc, std::optional<double> excitation,
                                 std::optional<long long> seed) {
  if (excitation) sc.setExcitation(*excitation);
  if (seed) {
    if (*seed < 0) throw py::value_error("seed must be >= 0, got " + std::to_string(*seed));
    sc.seed = static_cast<std::uint64_t>(*seed);
  }
  return sc;
}

motomu::Scenario scenarioFrom(const py::object& scenario) {
  if (py::isinstance<motomu::Scenario>(scenario)) return scenario.cast<motomu::Scenario>();
  return motomu::Scenario::fromYamlFile(fsPath(scenario));
}

py::dict segmentDict(const motomu::SegmentResult& s) {
  py::dict d;
  d["index"] = s.index;
  d["kind"] = motomu::toString(s.kind);
  d["wheel"] = s.wheel;
  d["t_start"] = s.t_start;
  d["t_end"] = s.t_end;
  d["requested"] = s.requested;
  d["excitation"] = s.excitation;
  d["excitation_log"] = s.excitation_log;
  d["target_mu"] = s.target_mu;
  d["achieved_mu"] = s.achieved_mu;
  d["tyre_mu_max"] = s.tyre_mu_max;
  d["capped"] = s.capped;
  d["complete"] = s.complete;
  d["converged"] = s.converged;
  d["peak_torque"] = s.peak_torque;
  return d;
}

// ---------------------------------------------------------------------------------- metrics

std::vector<double> toVector(const Array& a, const char* name) {
  if (a.ndim() != 1) throw py::value_error(std::string(name) + " must be one-dimensional");
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

py::object optionalValue(const std::optional<double>& v) {
  return v ? py::object(py::float_(*v)) : py::object(py::none());
}

/// A visited field as a Python value (an unset optional as None).
py::object fieldValue(const std::optional<double>& v) { return optionalValue(v); }
template <class T>
py::object fieldValue(const T& v) {
  return py::cast(v);
}

/// The window as a dict with the keys and order of a case's JSON (visitFields).
py::dict windowDict(const motomu::harness::WindowMetrics& w) {
  py::dict d;
  motomu::harness::visitFields(
      w, [&d](const char* name, const auto& field) { d[name] = fieldValue(field); });
  return d;
}

struct MetricInputs {
  std::vector<double> t, mu_true, mu_hat, steps;
};

MetricInputs metricInputs(const Array& t, const Array& mu_true, const Array& mu_hat,
                          const std::optional<Array>& step_times) {
  MetricInputs in{toVector(t, "t"), toVector(mu_true, "mu_true"), toVector(mu_hat, "mu_hat"), {}};
  if (in.mu_true.size() != in.t.size() || in.mu_hat.size() != in.t.size()) {
    throw py::value_error("t, mu_true and mu_hat must have the same length (" +
                          std::to_string(in.t.size()) + ", " + std::to_string(in.mu_true.size()) +
                          ", " + std::to_string(in.mu_hat.size()) + ")");
  }
  if (step_times) {
    in.steps = toVector(*step_times, "step_times");
  } else {
    // Steps where the true friction potential changes (exactly the schedule of a simulated log).
    in.steps = motomu::harness::stepTimesFromTruth(in.t, in.mu_true);
  }
  return in;
}

motomu::harness::RunMetrics runMetrics(const MetricInputs& in, double band, double rmse_skip_s) {
  motomu::harness::MetricOptions options;
  options.band = band;
  options.rmse_skip_s = rmse_skip_s;
  options.validate();
  return motomu::harness::computeRunMetrics(in.t, in.mu_true, in.mu_hat, in.steps, options);
}

int defaultJobs() {
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n > 0 ? static_cast<int>(n) : 1;
}

py::dict runMetricsDict(const motomu::harness::RunMetrics& r) {
  py::dict d;
  py::list windows;
  for (const auto& w : r.windows) windows.append(windowDict(w));
  d["windows"] = windows;
  motomu::harness::visitFields(
      r, [&d](const char* name, const auto& field) { d[name] = fieldValue(field); });
  d["converged_fraction"] = r.convergedFraction();
  return d;
}

py::array_t<double> arrayOf(const std::vector<double>& v) {
  auto a = newArray(v.size());
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

/// An entry of compare(estimators=[...]): a path-like or a string naming a .yaml/.yml file or
/// holding a directory separator is a config file, any other string a shipped name.
std::string compareConfigPath(const py::handle& entry) {
  if (!py::isinstance<py::str>(entry)) return fsPath(py::reinterpret_borrow<py::object>(entry));
  const std::string s = entry.cast<std::string>();
  const auto ends = [&s](const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  if (ends(".yaml") || ends(".yml") || s.find('/') != std::string::npos) return s;
  return motomu::estimatorConfigPath(s);
}

/// `motomu compare` as a dict: columns (the estimates.csv columns as arrays), estimators (one
/// dict each, with the metrics when the log has truth), step_times.
py::dict comparisonDict(const motomu::harness::Comparison& c) {
  py::dict columns;
  columns["t"] = arrayOf(c.t);
  columns["T1"] = arrayOf(c.T1);
  columns["T2"] = arrayOf(c.T2);
  columns["ax"] = arrayOf(c.ax);
  columns["utilisation"] = arrayOf(c.utilisation);
  if (!c.wet_class.empty()) {
    py::array_t<int> w(static_cast<py::ssize_t>(c.wet_class.size()));
    std::copy(c.wet_class.begin(), c.wet_class.end(), w.mutable_data());
    columns["wet_class"] = w;
  }
  if (c.hasTruth()) columns["mu_max"] = arrayOf(c.mu_true);
  py::list estimators;
  for (const auto& e : c.estimators) {
    columns[py::str("mu_hat_" + e.column)] = arrayOf(e.mu_hat);
    columns[py::str("mu_sigma_" + e.column)] = arrayOf(e.mu_sigma);
    py::dict d;
    d["name"] = e.name;
    d["column"] = e.column;
    d["type"] = e.type;
    d["config"] = e.config_path;
    d["real_time"] = e.real_time;
    d["statuses"] = e.statuses;
    d["update_us_mean"] =
        e.update_us.count() > 0
            ? py::object(py::float_(e.update_us.sum() / static_cast<double>(e.update_us.count())))
            : py::object(py::none());
    d["metrics"] = e.metrics ? py::object(runMetricsDict(*e.metrics)) : py::object(py::none());
    estimators.append(d);
  }
  py::dict out;
  out["columns"] = columns;
  out["estimators"] = estimators;
  out["step_times"] = arrayOf(c.step_times);
  return out;
}

}  // namespace

PYBIND11_MODULE(motomu, m) {
  m.doc() =
      "motomu: online friction-potential estimation for motorcycles (docs/python.md).\n"
      "Bindings over the C++ library: tyres, scenarios and simulation, estimators, the\n"
      "benchmark harness and its metrics, real-log import.";
#ifdef MOTOMU_VERSION
  m.attr("__version__") = MOTOMU_VERSION;
#endif

  // Exceptions: InputError keeps the C++ message (FILE:LINE: key 'KEY': what) and its parts.
  static py::handle input_error = PyErr_NewExceptionWithDoc(
      "motomu.InputError",
      "Bad input (config, .tir, log, description): the message names file, line and key; "
      "attributes file, line, key.",
      PyExc_ValueError, nullptr);
  m.attr("InputError") = input_error;
  static py::handle estimator_error = PyErr_NewExceptionWithDoc(
      "motomu.EstimatorError",
      "An estimator broke its contract (a non-finite estimate); never a NaN result.",
      PyExc_RuntimeError, nullptr);
  m.attr("EstimatorError") = estimator_error;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const motomu::InputError& e) {
      // The message may quote bytes of a binary file: never a UnicodeDecodeError instead.
      const auto text = [](const std::string& s) {
        return py::reinterpret_steal<py::object>(
            PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "backslashreplace"));
      };
      py::object exc = py::reinterpret_borrow<py::object>(input_error)(text(e.what()));
      exc.attr("file") = text(e.file());
      exc.attr("line") = e.line();
      exc.attr("key") = text(e.key());
      PyErr_SetObject(input_error.ptr(), exc.ptr());
    } catch (const NonFiniteEstimate& e) {
      PyErr_SetString(estimator_error.ptr(), e.what());
    }
  });

  m.def("data_path", &motomu::dataPath, py::arg("relative"),
        "Absolute path of a shipped file, e.g. "
        "data_path('benchmarks/scenarios/paper_sawtooth.yaml').");
  // Docstrings generated from the registry and its option tables (static: pybind11 keeps the
  // pointers).
  static const std::string types_doc = estimatorTypesDoc();
  static const std::string estimator_types_doc =
      "The registered estimator types, sorted as the registry lists them.\n\n" + types_doc;
  m.def(
      "estimator_types", [] { return motomu::estimatorRegistry().types(); },
      estimator_types_doc.c_str());
  m.def(
      "estimator_options",
      [](const std::string& type) {
        std::string known;
        for (const motomu::EstimatorTypeInfo& t : motomu::estimatorTypes()) {
          if (t.type != type) {
            known += (known.empty() ? "" : ", ") + t.type;
            continue;
          }
          py::list out;
          for (const motomu::NumericOption& o : t.numeric_options) {
            py::dict d;
            d["key"] = o.key;
            d["min"] = o.min;
            d["max"] = o.max;
            d["scale"] = o.scale == motomu::OptionScale::kLog ? "log" : "linear";
            d["kind"] = o.kind == motomu::OptionKind::kInteger ? "integer" : "real";
            out.append(d);
          }
          return out;
        }
        throw py::value_error("unknown estimator type '" + type + "' (known: " + known + ")");
      },
      py::arg("type"),
      "The numeric `options:` keys of an estimator type with their valid ranges, from the table\n"
      "its config reader checks (the ranges `motomu tune` searches): a list of {key, min, max,\n"
      "scale: 'linear'|'log', kind: 'real'|'integer'}; empty for a wrapper type (aligned,\n"
      "fused, two-timescale). ValueError for an unknown type.");
  m.def(
      "shipped_estimators",
      [] {
        std::vector<motomu::ShippedEstimator> shipped;
        {
          py::gil_scoped_release release;
          shipped = motomu::shippedEstimators();
        }
        py::list out;
        for (const motomu::ShippedEstimator& e : shipped) {
          py::dict d;
          d["name"] = e.name;
          d["type"] = e.type;
          d["description"] = e.description;
          d["path"] = e.path;
          d["default"] = e.name == motomu::kDefaultEstimator;
          out.append(d);
        }
        return out;
      },
      "Every shipped estimator config (benchmarks/estimators/*.yaml in the data directory),\n"
      "sorted by name, as `motomu estimators` lists them: a list of {name, type, description\n"
      "(its one-line `description:`), path, default (True for the one Estimator.shipped()\n"
      "builds without a name)}. InputError naming file, line and key for a config that cannot\n"
      "be read.");

  // ---------------------------------------------------------------------------------- Tyre
  py::class_<motomu::MfTyre>(m, "Tyre",
                             "A Magic Formula tyre read from a TNO .tir file (pure longitudinal).")
      .def_static(
          "from_tir", [](const py::object& path) { return motomu::MfTyre::fromFile(fsPath(path)); },
          py::arg("path"), "Reads a .tir file; bad files raise InputError.")
      .def(
          "fx",
          [](const motomu::MfTyre& tyre, py::object fz, py::object kappa, py::object gamma,
             py::object vx, py::object p) {
            if (vx.is_none()) vx = py::float_(tyre.longvl);
            auto f = py::vectorize([&tyre](double fz_, double kappa_, double gamma_, double vx_,
                                           double p_) {
              requireTyreInputs(tyre, fz_, kappa_, gamma_, vx_, p_);
              return motomu::pureLongitudinalForce<double>(tyre, fz_, kappa_, gamma_, vx_, p_).fx;
            });
            return broadcastOrValueError([&] {
              return f(Array::ensure(fz), Array::ensure(kappa), Array::ensure(gamma),
                       Array::ensure(vx), Array::ensure(p));
            });
          },
          py::arg("fz"), py::arg("kappa"), py::arg("gamma") = 0.0, py::arg("vx") = py::none(),
          py::arg("p") = 0.0,
          "Pure longitudinal force F_x0 [N] (Pacejka 4.E1-4.E18), broadcast over numpy arrays.\n"
          "fz [N], kappa [-], gamma [rad], vx [m/s] (default LONGVL), p [Pa] (0: INFLPRES).")
      .def(
          "peak_friction",
          [](const motomu::MfTyre& tyre, py::object fz, py::object gamma) {
            auto f = py::vectorize([&tyre](double fz_, double gamma_) {
              requireTyreInputs(tyre, fz_, 0.0, gamma_, 0.0, 0.0);
              return motomu::peakFriction(tyre, fz_, gamma_);
            });
            return broadcastOrValueError(
                [&] { return f(Array::ensure(fz), Array::ensure(gamma)); });
          },
          py::arg("fz"), py::arg("gamma") = 0.0,
          "mu_x = D_x / F_z at load fz [N] (incl. LMUX), broadcast over numpy arrays.")
      .def("set_scaling", &motomu::MfTyre::setScaling, py::arg("name"), py::arg("value"),
           "Overrides a scaling factor (LMUX, LKX, LFZO, LCX, LEX, LHX, LVX); ValueError if "
           "unknown.")
      .def("scaling", &motomu::MfTyre::scaling, py::arg("name"))
      .def_property_readonly("source", [](const motomu::MfTyre& t) { return t.source; })
      .def_property_readonly("version",
                             [](const motomu::MfTyre& t) { return motomu::toString(t.version); })
      .def_property_readonly("unloaded_radius",
                             [](const motomu::MfTyre& t) { return t.unloaded_radius; })
      .def_property_readonly("fnomin", [](const motomu::MfTyre& t) { return t.fnomin; })
      .def_property_readonly("nompres", [](const motomu::MfTyre& t) { return t.nompres; })
      .def_property_readonly("inflpres", [](const motomu::MfTyre& t) { return t.inflpres; })
      .def_property_readonly("longvl", [](const motomu::MfTyre& t) { return t.longvl; })
      .def("__repr__", [](const motomu::MfTyre& t) {
        return "<motomu.Tyre " + t.source + " (" + motomu::toString(t.version) + ")>";
      });

  // ---------------------------------------------------------------------------------- Scenario
  py::class_<PySimulation>(m, "Simulation", "The result of Scenario.simulate().")
      .def_property_readonly(
          "log", [](const PySimulation& s) { return logToDict(s.result.log); },
          "The measurement log with truth: dict of float64 arrays.")
      .def_property_readonly(
          "friction_steps",
          [](const PySimulation& s) {
            py::list out;
            for (const auto& f : s.result.friction_steps) {
              py::dict d;
              d["t"] = f.t;
              d["lambda_before"] = f.lambda_before;
              d["lambda_after"] = f.lambda_after;
              d["mu_max_before"] = f.mu_max_before;
              d["mu_max_after"] = f.mu_max_after;
              out.append(d);
            }
            return out;
          },
          "Friction changes as applied (first plant step at or after each).")
      .def_property_readonly(
          "segments",
          [](const PySimulation& s) {
            py::list out;
            for (const auto& seg : s.result.segments) out.append(segmentDict(seg));
            return out;
          },
          "Sawtooth/braking ramps: requested and reached excitation per ramp.")
      .def_property_readonly(
          "excitation_reached",
          [](const PySimulation& s) {
            std::vector<double> out;
            for (const auto& seg : s.result.segments) {
              if (seg.complete) out.push_back(seg.excitation_log);
            }
            return py::array_t<double>(static_cast<py::ssize_t>(out.size()), out.data());
          },
          "excitation_log of every complete ramp (what the suites report).")
      .def_property_readonly("events",
                             [](const PySimulation& s) {
                               py::list out;
                               for (const auto& e : s.result.events) {
                                 py::dict d;
                                 d["type"] = motomu::toString(e.type);
                                 d["t"] = e.t;
                                 d["wheel"] = e.wheel;
                                 d["vx"] = e.vx;
                                 d["t_end"] = e.t_end;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("stopped_early",
                             [](const PySimulation& s) { return s.result.stopped_early; })
      .def_property_readonly("t_end", [](const PySimulation& s) { return s.result.t_end; })
      .def_property_readonly("mu_reference",
                             [](const PySimulation& s) { return s.result.mu_reference; });

  py::class_<motomu::Scenario>(m, "Scenario",
                               "A simulation scenario read from YAML (docs/plant.md).")
      .def(py::init(
               [](const py::object& path) { return motomu::Scenario::fromYamlFile(fsPath(path)); }),
           py::arg("path"))
      .def_static(
          "from_yaml",
          [](const py::object& path) { return motomu::Scenario::fromYamlFile(fsPath(path)); },
          py::arg("path"))
      .def_readonly("name", &motomu::Scenario::name)
      .def_readonly("description", &motomu::Scenario::description)
      .def_readonly("source", &motomu::Scenario::source)
      .def_property(
          "duration", [](const motomu::Scenario& s) { return s.duration; },
          [](motomu::Scenario& s, double v) {
            motomu::Scenario check = s;  // the scenario's own rules, at once, not at simulate()
            check.duration = v;
            try {
              check.validate();
            } catch (const std::invalid_argument& e) {
              throw py::value_error(std::string("duration: ") + e.what());
            }
            s.duration = v;
          },
          "Simulated time, s; a value the scenario's rules refuse raises ValueError.")
      .def_property(
          "seed", [](const motomu::Scenario& s) { return s.seed; },
          [](motomu::Scenario& s, long long v) {
            if (v < 0) throw py::value_error("seed must be >= 0");
            s.seed = static_cast<std::uint64_t>(v);
          })
      .def_property_readonly("rate", [](const motomu::Scenario& s) { return s.sensors.rate; })
      .def_property_readonly(
          "excitation", [](const motomu::Scenario& s) { return s.manoeuvre.excitation; },
          "The requested excitation of the manoeuvre.")
      .def("set_excitation", &motomu::Scenario::setExcitation, py::arg("e"))
      .def("set_tyre_scaling", &motomu::Scenario::setTyreScaling, py::arg("which"), py::arg("name"),
           py::arg("value"))
      .def_property_readonly("friction", &frictionSteps,
                             "The lambda_mux schedule: list of {t, lambda_mux}.")
      .def_property_readonly("step_times", &stepTimes,
                             "Friction step instants as the harness scores them.")
      .def(
          "simulate",
          [](const motomu::Scenario& sc, std::optional<double> excitation,
             std::optional<long long> seed) {
            const motomu::Scenario s = prepareScenario(sc, excitation, seed);
            py::gil_scoped_release release;
            return PySimulation{motomu::simulate(s)};
          },
          py::arg("excitation") = py::none(), py::arg("seed") = py::none(),
          "Runs the scenario; returns a Simulation (log, friction_steps, segments, ...).");

  m.def(
      "simulate",
      [](const py::object& scenario, std::optional<double> excitation,
         std::optional<long long> seed, bool truth) {
        const motomu::Scenario s = prepareScenario(scenarioFrom(scenario), excitation, seed);
        motomu::SimulationResult r;
        {
          py::gil_scoped_release release;
          r = motomu::simulate(s);
        }
        if (!truth) r.log.truth.clear();
        return logToDict(r.log);
      },
      py::arg("scenario"), py::arg("excitation") = py::none(), py::arg("seed") = py::none(),
      py::arg("truth") = true,
      "Simulates a scenario (path or Scenario) like `motomu simulate`; returns the log as a\n"
      "dict of float64 arrays (t, T1, T2, ax, omega1, omega2 and, with truth, vx, ..., mu_max).");

  // ---------------------------------------------------------------------------------- logs
  m.def(
      "read_log",
      [](const py::object& path) { return logToDict(motomu::readLogCsv(fsPath(path))); },
      py::arg("path"), "Reads a canonical log CSV (as `motomu estimate --log` does).");
  m.def(
      "write_log",
      [](const py::object& log, const py::object& path) {
        motomu::writeLogCsv(dictToLog(log, TruthColumns::kReadWhenComplete), fsPath(path));
      },
      py::arg("log"), py::arg("path"),
      "Writes a log (mapping of arrays) as the canonical CSV (%.17g, truth when complete).");
  m.def(
      "import_log",
      [](const py::object& path, const py::object& format) {
        motomu::ImportReport report;
        motomu::MeasurementLog log;
        const std::string p = fsPath(path), f = fsPath(format);
        {
          py::gil_scoped_release release;
          log = motomu::importLog(p, motomu::LogFormat::fromYamlFile(f), &report);
        }
        return logToDict(log);
      },
      py::arg("path"), py::arg("format"),
      "Imports a logger CSV with its description YAML (docs/log_import.md) like `motomu import`.");

  // ---------------------------------------------------------------------------------- Estimator
  py::class_<motomu::Estimate>(m, "Estimate", "One estimator update.")
      .def_readonly("t", &motomu::Estimate::t)
      .def_readonly("mu_max", &motomu::Estimate::mu_max)
      .def_readonly("mu_sigma", &motomu::Estimate::mu_sigma)
      .def_readonly("vx", &motomu::Estimate::vx)
      .def_readonly("omega1", &motomu::Estimate::omega1)
      .def_readonly("omega2", &motomu::Estimate::omega2)
      .def_property_readonly("status",
                             [](const motomu::Estimate& e) { return motomu::toString(e.status); })
      .def_readonly("detail", &motomu::Estimate::detail)
      .def_readonly("update_us", &motomu::Estimate::update_us)
      .def_readonly("iterations", &motomu::Estimate::iterations)
      .def("__repr__", [](const motomu::Estimate& e) {
        return "<motomu.Estimate t=" + std::to_string(e.t) + " mu_max=" + std::to_string(e.mu_max) +
               " status=" + motomu::toString(e.status) + ">";
      });

  static const std::string estimator_doc =
      "A friction-potential estimator of any registered type, built from an estimator config\n"
      "(a YAML file, a shipped name or a dict; docs/python.md):\n"
      "Estimator.shipped(name), Estimator.from_config(path), Estimator.from_dict(config).\n\n" +
      types_doc;
  static const std::string from_config_doc =
      "Builds from an estimator config YAML (as `motomu estimate --config`); bike=,\n"
      "front_tyre=, rear_tyre= replace the model's files (as --bike, --front-tyre,\n"
      "--rear-tyre).\n\n" +
      types_doc;
  static const std::string from_dict_doc =
      "Builds from an estimator config given as a mapping, exactly as from_config builds the\n"
      "same keys read from a file: {'type': 'ekf', 'name': ..., 'model': {...}, 'options':\n"
      "{...}} (nested dicts, lists, str, int, float, bool, None, path-likes). The same checks\n"
      "and messages as a file: InputError with file '<dict>', line 0 and the key path (e.g.\n"
      "'options.q_mu'); relative paths in it (model files, an inner config) are relative to the\n"
      "working directory. The mapping is copied: changing it later changes nothing (reset()\n"
      "and run() rebuild from the copy). bike=, front_tyre=, rear_tyre= as in from_config.\n\n" +
      types_doc;
  std::string shipped_names;
  try {
    for (const std::string& n : motomu::shippedEstimatorNames()) {
      shipped_names += (shipped_names.empty() ? "" : ", ") + n;
    }
  } catch (const std::exception&) {
    shipped_names.clear();  // no data directory: the docstring names none
  }
  static const std::string shipped_doc =
      "A shipped config: benchmarks/estimators/NAME.yaml (default: the recommended one);\n"
      "bike=, front_tyre=, rear_tyre= as in from_config. shipped_estimators() lists them with\n"
      "their descriptions" +
      (shipped_names.empty() ? std::string(".") : "; installed: " + shipped_names + ".") + "\n\n" +
      types_doc;

  py::class_<PyEstimator>(m, "Estimator", estimator_doc.c_str())
      .def_static(
          "from_config",
          [](const py::object& path, const py::object& bike, const py::object& front_tyre,
             const py::object& rear_tyre) {
            return PyEstimator::fromConfig(fsPath(path), modelFiles(bike, front_tyre, rear_tyre));
          },
          py::arg("path"), py::kw_only(), py::arg("bike") = py::none(),
          py::arg("front_tyre") = py::none(), py::arg("rear_tyre") = py::none(),
          from_config_doc.c_str())
      .def_static(
          "from_dict",
          [](const py::object& config, const py::object& bike, const py::object& front_tyre,
             const py::object& rear_tyre) {
            if (!py::isinstance(config, py::module_::import("collections.abc").attr("Mapping"))) {
              throw motomu::InputError(
                  kDictConfig, 0, "",
                  "expected an estimator config mapping (a dict), got a " +
                      py::str(py::type::of(config).attr("__name__")).cast<std::string>());
            }
            const YAML::Node node = yamlFromPython(config, "");
            return PyEstimator::fromNode(node, kDictConfig,
                                         modelFiles(bike, front_tyre, rear_tyre));
          },
          py::arg("config"), py::kw_only(), py::arg("bike") = py::none(),
          py::arg("front_tyre") = py::none(), py::arg("rear_tyre") = py::none(),
          from_dict_doc.c_str())
      .def_static(
          "shipped",
          [](const std::optional<std::string>& name, const py::object& bike,
             const py::object& front_tyre, const py::object& rear_tyre) {
            const std::string path =
                name ? motomu::estimatorConfigPath(*name) : motomu::defaultEstimatorConfigPath();
            return PyEstimator::fromConfig(path, modelFiles(bike, front_tyre, rear_tyre));
          },
          py::arg("name") = py::none(), py::kw_only(), py::arg("bike") = py::none(),
          py::arg("front_tyre") = py::none(), py::arg("rear_tyre") = py::none(),
          shipped_doc.c_str())
      .def_property_readonly("model",
                             [](const PyEstimator& e) {
                               return e.models.empty() ? py::object(py::none())
                                                       : py::object(modelDict(e.models.front()));
                             })
      .def_property_readonly("models",
                             [](const PyEstimator& e) {
                               py::list out;
                               for (const auto& m : e.models) out.append(modelDict(m));
                               return out;
                             })
      .def_property_readonly("name", [](const PyEstimator& e) { return e.display_name; })
      .def_property_readonly("type",
                             [](const PyEstimator& e) { return std::string(e.estimator->name()); })
      .def_property_readonly("config", [](const PyEstimator& e) { return e.config_path; })
      .def(
          "update",
          [](PyEstimator& e, double t, double T1, double T2, double ax, double omega1,
             double omega2) {
            motomu::Sample s;
            s.t = t;
            s.T1 = T1;
            s.T2 = T2;
            s.ax = ax;
            s.omega1 = omega1;
            s.omega2 = omega2;
            const motomu::Estimate est = e.estimator->update(s);
            checkFinite(est, e);
            return est;
          },
          py::arg("t"), py::arg("T1"), py::arg("T2"), py::arg("ax"), py::arg("omega1"),
          py::arg("omega2"), "One causal update (SI units; NaN = not measured).")
      .def(
          "run",
          [](PyEstimator& e, const py::object& log, const std::optional<py::object>& format) {
            std::optional<std::string> f;
            if (format && !format->is_none()) f = fsPath(*format);
            const motomu::MeasurementLog l = loadLog(log, f);
            const bool file = py::isinstance<py::str>(log) || py::hasattr(log, "__fspath__");
            return runEstimator(e, l, file ? fsPath(log) : std::string());
          },
          py::arg("log"), py::arg("format") = py::none(),
          "Replays a whole log (mapping of arrays, canonical CSV path, or logger CSV path with\n"
          "format=DESCRIPTION.yaml) in C++ on a fresh estimator of this config: every run starts\n"
          "from the config's initial state and leaves the state of update() as it was. Returns\n"
          "t, mu_max, mu_sigma, vx, omega1, omega2, update_us (float64), iterations (int32) and\n"
          "status (str) arrays. A fused estimator (type fused) replays the log's road-condition\n"
          "columns wet_class, water_height_mm, wet_confidence[, wet_water_probability] and\n"
          "refuses a log without them (InputError, key wet_class), as `motomu estimate`.\n"
          "Ctrl-C raises KeyboardInterrupt within a few thousand samples.")
      .def(
          "reset", [](PyEstimator& e) { e.estimator = e.fresh(); },
          "Back to the config's initial state: the next update() is the first sample again.");

  m.def(
      "compare",
      [](const py::object& log, const py::list& estimators, const std::optional<py::object>& format,
         const py::object& bike, const py::object& front_tyre, const py::object& rear_tyre,
         std::optional<int> jobs) {
        if (estimators.empty()) throw py::value_error("estimators= names no estimator");
        if (jobs && *jobs < 0) throw py::value_error("jobs must be >= 0 (0: in this process)");
        std::vector<std::string> paths;
        for (const py::handle& e : estimators) paths.push_back(compareConfigPath(e));
        motomu::MeasurementLog l;
        std::string log_file;  // empty for a mapping of arrays
        if (py::isinstance<py::str>(log) || py::hasattr(log, "__fspath__")) {
          std::optional<std::string> f;
          if (format && !format->is_none()) f = fsPath(*format);
          l = loadLog(log, f);
          log_file = fsPath(log);
        } else {
          if (format && !format->is_none()) {
            throw py::value_error("format= applies to a log file path, not to arrays");
          }
          l = dictToLog(log, TruthColumns::kReadWhenComplete);
        }
        const motomu::ModelFiles replace = modelFiles(bike, front_tyre, rear_tyre);
        motomu::harness::Comparison c;
        SignalCheck signals;  // Ctrl-C: KeyboardInterrupt with every worker gone
        try {
          py::gil_scoped_release release;
          std::vector<motomu::harness::LoadedEstimator> loaded;
          for (const std::string& p : paths) {
            loaded.push_back(motomu::harness::loadEstimator(p, replace));
            motomu::harness::requireRoadConditions(*loaded.back().estimator, l, log_file);
          }
          c = motomu::harness::compareEstimators(l, loaded, jobs ? *jobs : defaultJobs(), {},
                                                 signals.function());
        } catch (const motomu::harness::RunCancelled&) {
          signals.rethrow();
        }
        return comparisonDict(c);
      },
      py::arg("log"), py::kw_only(), py::arg("estimators"), py::arg("format") = py::none(),
      py::arg("bike") = py::none(), py::arg("front_tyre") = py::none(),
      py::arg("rear_tyre") = py::none(), py::arg("jobs") = py::none(),
      "Several estimators over one log, like `motomu compare` (docs/python.md). log: a log\n"
      "CSV path (format=DESCRIPTION.yaml for a logger CSV) or a mapping of arrays (truth\n"
      "columns scored when all present); estimators: shipped names or config paths (a str\n"
      "ending in .yaml/.yml or holding '/', or a path-like). Returns {'columns': the\n"
      "estimates.csv columns as arrays, 'estimators': [{name, column, type, config,\n"
      "real_time, statuses, update_us_mean, metrics}], 'step_times'}; metrics as\n"
      "metrics.run_metrics, None without truth. jobs: worker processes (default: CPUs).\n"
      "Ctrl-C raises KeyboardInterrupt within milliseconds, with every worker gone.");

  // ---------------------------------------------------------------------------------- suites
  m.def(
      "run_suite",
      [](const std::optional<py::object>& path, std::optional<int> jobs, bool quick,
         std::optional<int> seeds, const std::optional<py::object>& out, bool figures) {
        const std::string suite_path = path && !path->is_none()
                                           ? fsPath(*path)
                                           : motomu::dataPath("benchmarks/suites/paper.yaml");
        motomu::harness::Suite suite = motomu::harness::Suite::fromFile(suite_path);
        if (quick) suite.applyQuick();
        if (seeds) {
          if (*seeds < 1) throw py::value_error("seeds must be >= 1");
          suite.setSeeds(*seeds);
        }
        if (jobs && *jobs < 0) throw py::value_error("jobs must be >= 0 (0: in this process)");
        motomu::harness::RunOptions options;
        py::object tmp = py::none();
        if (out && !out->is_none()) {
          options.out_dir = fsPath(*out);
        } else {
          tmp =
              py::module_::import("tempfile").attr("mkdtemp")(py::arg("prefix") = "motomu-suite-");
          options.out_dir = py::str(tmp);
        }
        options.jobs = jobs ? *jobs : defaultJobs();
        options.figures = figures;
        SignalCheck signals;  // Ctrl-C: KeyboardInterrupt after the cleanup
        options.cancelled = signals.function();
        motomu::harness::RunOutput result;
        const auto removeTemporary = [&tmp]() {
          if (!tmp.is_none()) py::module_::import("shutil").attr("rmtree")(tmp, true);
        };
        try {
          py::gil_scoped_release release;
          result = motomu::harness::runSuite(suite, options);
        } catch (const motomu::harness::RunCancelled&) {
          removeTemporary();
          signals.rethrow();
        } catch (...) {
          removeTemporary();
          throw;
        }
        removeTemporary();
        py::object summary = py::module_::import("json").attr("loads")(result.summary.dump());
        return summary;
      },
      py::arg("path") = py::none(), py::kw_only(), py::arg("jobs") = py::none(),
      py::arg("quick") = false, py::arg("seeds") = py::none(), py::arg("out") = py::none(),
      py::arg("figures") = false,
      "Runs a benchmark suite like `motomu run` and returns summary.json as a dict. Without\n"
      "out= the outputs go to a temporary directory that is removed afterwards. Ctrl-C\n"
      "raises KeyboardInterrupt within milliseconds: the worker processes are killed, the\n"
      "temporary directory removed, and an out= directory keeps no report.");

  // ---------------------------------------------------------------------------------- metrics
  py::module_ metrics = m.def_submodule(
      "metrics", "The harness's metric functions (docs/harness.md), on plain arrays.");
  py::module_::import("sys").attr("modules")["motomu.metrics"] = metrics;
  metrics.def(
      "adaption_delays",
      [](const Array& t, const Array& mu_true, const Array& mu_hat, double band,
         const std::optional<Array>& step_times) {
        const MetricInputs in = metricInputs(t, mu_true, mu_hat, step_times);
        const auto r = runMetrics(in, band, 1.0);
        py::list out;
        for (const auto& w : r.windows) {
          if (w.index > 0) out.append(optionalValue(w.delay_s));
        }
        return out;
      },
      py::arg("t"), py::arg("mu_true"), py::arg("mu_hat"), py::arg("band") = 0.10,
      py::arg("step_times") = py::none(),
      "Adaption delay [s] of every friction step (None: not converged), as the suites compute\n"
      "it. step_times default: the samples where mu_true changes.");
  metrics.def(
      "run_metrics",
      [](const Array& t, const Array& mu_true, const Array& mu_hat, double band,
         const std::optional<Array>& step_times, double rmse_skip_s) {
        const MetricInputs in = metricInputs(t, mu_true, mu_hat, step_times);
        return runMetricsDict(runMetrics(in, band, rmse_skip_s));
      },
      py::arg("t"), py::arg("mu_true"), py::arg("mu_hat"), py::arg("band") = 0.10,
      py::arg("step_times") = py::none(), py::arg("rmse_skip_s") = 1.0,
      "All metrics of one run (windows with delay and first entry, RMSE, max |error|).");
  metrics.def(
      "excitation_threshold",
      [](const std::vector<std::tuple<double, long, long>>& points, double required) {
        std::vector<motomu::harness::SweepCount> counts;
        for (const auto& [e, c, n] : points) counts.push_back({e, c, n});
        const auto r = motomu::harness::excitationThreshold(counts, required);
        return optionalValue(r);
      },
      py::arg("points"), py::arg("required") = 0.95,
      "Lowest excitation from which every grid value converges in >= required of the steps;\n"
      "points: (excitation, converged, total) tuples. None if even the highest fails.");
}

#pragma once
/// @file estimator_model.hpp
/// What an estimator presumes about the bike and its tyres. No YAML here: the config reader
/// (`EstimatorModel::fromConfig`, estimator_factory.cpp) is parsing code.

#include <functional>
#include <string>

#include "motomu/tyre/tyre.hpp"
#include "motomu/vehicle/motorcycle.hpp"

namespace motomu {

class ConfigMap;

/// How an estimator model's simplified MFs were made.
enum class SimplifiedMfSource {
  kRule,  ///< SimplifiedMf::fromTyre of the .tir files (docs/tyre_models.md)
  kFile,  ///< the coefficients of a `motomu fit --simplified` file (`simplified_mf_file`)
  kFit,   ///< fitted to the full MF at construction over the bike's loads and slips
};
const char* toString(SimplifiedMfSource source);  ///< "rule", "file", "fit"

/// What `simplified_mf: fit` asks for: the simplified MF of each tyre fitted to the tyre's full
/// MF over the loads and slips of `bike` (docs/identification.md, "Fitted at construction").
struct SimplifiedMfFitRequest {
  BikeParameters bike;
  MfTyre front, rear;      ///< the full MF tyres (.tir)
  bool same_tyres = true;  ///< one simplified MF for both wheels (started from the rear tyre)
  SlipStiffnessLaw stiffness_law = SlipStiffnessLaw::kFull;
};

/// The fitted simplified MFs (front == rear for same_tyres) and a one-line account of the fit.
struct SimplifiedMfFitOutcome {
  SimplifiedMf front, rear;
  std::string summary;  ///< e.g. points and rms friction error before -> after
};

/// The routine behind `simplified_mf: fit`. The estimator layers do not link the fit
/// (identification, NLopt): the caller that assembles the registry installs one
/// (EstimatorRegistry::setSimplifiedMfFitter; the harness registry installs
/// identification::cachedSimplifiedMfFitter()).
using SimplifiedMfFitter = std::function<SimplifiedMfFitOutcome(const SimplifiedMfFitRequest&)>;

/// Files that replace those a config's `model:` block names (`motomu estimate --bike FILE
/// --front-tyre F --rear-tyre R`); an empty field keeps the config's.
struct ModelFiles {
  std::string bike, front_tyre, rear_tyre;
  bool empty() const { return bike.empty() && front_tyre.empty() && rear_tyre.empty(); }
};

/// The model an estimator works with (what it presumes about the bike and tyres).
struct EstimatorModel {
  BikeParameters bike;  ///< default: data/bikes/sport_tourer.yaml
  SimplifiedMf front;   ///< from the front tyre file
  SimplifiedMf rear;    ///< from the rear tyre file
  double v_min = 1.0;   ///< m/s, slip denominator floor

  // Where the model came from (reports: `motomu estimate` prints it); not used by the math.
  std::string bike_file;  ///< the bike YAML read
  /// The .tir files the simplified MFs come from (empty for kFile; with same_tyres and kRule
  /// the front file is not used: the rear tyre's MF is on both wheels).
  std::string front_tyre_file, rear_tyre_file;
  bool same_tyres = true;  ///< the rear tyre's simplified MF on both wheels
  SimplifiedMfSource simplified_source = SimplifiedMfSource::kRule;
  std::string simplified_mf_file;  ///< kFile: the fitted file
  std::string fit_summary;         ///< kFit: SimplifiedMfFitOutcome::summary
  /// kFit: the config said simplified_mf_file, replaced by the fit because ModelFiles changed
  /// the bike or a tyre (the file was fitted for the config's bike and tyres).
  bool fit_replaced_file = false;

  /// Keys: bike (path), front_tyre (path), rear_tyre (path), same_tyres (bool, default true:
  /// the paper presumes equal characteristics, both use the rear tyre's simplified MF),
  /// simplified_mf {stiffness_law: full|linear|proportional, sign_dependent_curvature: bool,
  /// reference_load} or `simplified_mf: fit` (fitted to the full MFs at construction over the
  /// bike's own loads and slips by `fitter`; same_tyres: one MF for both wheels or each its
  /// own), v_min; or, instead of the tyre keys, simplified_mf_file (path): the simplified MFs
  /// fitted by `motomu fit --simplified` (same_tyres and the coefficients from that file).
  /// Paths relative to the config file; without `bike`, `default_bike` (when not empty) or
  /// the shipped sport tourer. `replace` overrides bike and tyre files; with a replaced file a
  /// simplified_mf_file model is fitted instead (the file's same_tyres kept).
  /// @throws InputError naming file, line and key for a bad value or file, and for
  /// `simplified_mf: fit` without a fitter.
  static EstimatorModel fromConfig(const ConfigMap& map, const std::string& default_bike,
                                   const ModelFiles& replace, const SimplifiedMfFitter& fitter);
  /// fromConfig without replaced files or fitter.
  static EstimatorModel fromConfig(const ConfigMap& map, const std::string& default_bike = "");
  /// The shipped bike and tyres (data/).
  static EstimatorModel defaults();
  /// One line: bike name and file, tyre files, how the simplified MFs were made.
  std::string describe() const;
};

}  // namespace motomu

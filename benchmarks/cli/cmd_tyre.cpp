/// @file cmd_tyre.cpp
/// `motomu tyre`: evaluate the full Magic Formula F_x0 of a `.tir` file at CSV points, print a
/// mu-kappa curve (dry vs wet via --scale LMUX=...), or tabulate the simplified-MF mismatch.
///
///   motomu tyre --tir FILE --points POINTS.csv [--scale NAME=VALUE]...
///       POINTS.csv header `Fz,kappa,gamma,Vx,P` (N, -, rad, m/s, Pa; P = 0 = INFLPRES);
///       stdout `Fz,kappa,gamma,Vx,P,Fx,mux,Kxk` (P as used), %.17g.
///   motomu tyre --tir FILE --curve --fz FZ [--kappa-min K] [--kappa-max K] [--n N]
///       [--gamma G] [--vx V] [--pressure P] [--simplified] [--scale NAME=VALUE]...
///       stdout `kappa,Fx,mu` (mu = Fx/Fz), with --simplified also `Fx_simplified,mu_simplified`
///       (simplified MF of SimplifiedMf::fromTyre with mu_max = mu_x(F_z)).
///   motomu tyre --tir FILE --mismatch [--fz FZ]... [--scale NAME=VALUE]...
///       max |F_x,simplified - F_x0| over kappa in [-0.3, 0.3] for every stiffness law, at
///       0.5/0.75/1/1.25/1.5 FNOMIN LFZO (or the given loads), with mu_max = mu_x(F_z)
///       ("local", shape error only) and mu_max = mu_x(F_z0') ("fixed", plus the PDX2 load
///       dependence of the friction).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "command.hpp"
#include "motomu/core/error.hpp"
#include "motomu/tyre/tyre.hpp"

namespace {

struct Options {
  std::string tir;
  std::string points;
  bool curve = false;
  bool mismatch = false;
  bool simplified = false;
  std::vector<double> fz;
  double kappa_min = -0.5, kappa_max = 0.5;
  int n = 201;
  double gamma = 0.0, vx = 20.0, pressure = 0.0;
  std::vector<std::string> scales;
};

const char* kCommandLine = "command line";

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

motomu::MfTyre loadTyre(const Options& o) {
  motomu::MfTyre t = motomu::MfTyre::fromFile(o.tir);
  for (const std::string& s : o.scales) {
    const size_t eq = s.find('=');
    const std::string name = trim(s.substr(0, eq));
    if (eq == std::string::npos || name.empty())
      throw motomu::InputError(kCommandLine, 0, "--scale",
                               "expected NAME=VALUE (e.g. LMUX=0.7), got '" + s + "'");
    const std::string value = trim(s.substr(eq + 1));
    double v = 0;
    if (!motomu::parseDecimalNumber(value, &v))
      throw motomu::InputError(kCommandLine, 0, "--scale " + name,
                               "expected a finite decimal number after '=', got '" + value + "'");
    try {
      t.setScaling(name, v);
    } catch (const std::invalid_argument& e) {
      throw motomu::InputError(kCommandLine, 0, "--scale " + name, e.what());
    }
  }
  return t;
}

const char* kColumns[] = {"Fz", "kappa", "gamma", "Vx", "P"};

/// Plausible inputs of F_x0 (the ranges docs/tyre_models.md gives): a load in
/// [0, 10 F'_z0], |kappa| <= 10, |gamma| <= 1.5 rad, |V_x| <= 1000 m/s, a pressure of 0 (the
/// file's INFLPRES) or in [1e4, 1e7] Pa. Returns what is wrong with value `v` of input `c`
/// (index into kColumns), empty if it is plausible.
std::string implausible(const motomu::MfTyre& t, int c, double v) {
  std::ostringstream msg;
  const double fz_max = 10.0 * t.fnomin * t.lfzo;
  if (!std::isfinite(v)) {
    msg << "expected a finite number, got " << v;
  } else if (c == 0 && !(v >= 0 && v <= fz_max)) {
    msg << "expected a load in [0, " << fz_max << "] N (0..10 LFZO FNOMIN), got " << v;
  } else if (c == 1 && !(std::abs(v) <= 10.0)) {
    msg << "expected a slip in [-10, 10], got " << v;
  } else if (c == 2 && !(std::abs(v) <= 1.5)) {
    msg << "expected a camber in [-1.5, 1.5] rad, got " << v;
  } else if (c == 3 && !(std::abs(v) <= 1000.0)) {
    msg << "expected a speed in [-1000, 1000] m/s, got " << v;
  } else if (c == 4 && !(v == 0 || (v >= 1e4 && v <= 1e7))) {
    msg << "expected a pressure of 0 Pa (the file's INFLPRES) or in [1e4, 1e7] Pa, got " << v;
  }
  return msg.str();
}

void requirePlausible(const motomu::MfTyre& t, int c, double v, const std::string& option) {
  const std::string why = implausible(t, c, v);
  if (!why.empty()) throw motomu::InputError(kCommandLine, 0, option, why);
}

int runPoints(const Options& o, const motomu::MfTyre& t) {
  std::ifstream in(o.points, std::ios::binary);
  if (!in) throw motomu::InputError(o.points, 0, "", "cannot open the points file");
  std::string line;
  int n = 0;
  bool header = false;
  std::vector<std::string> out;
  out.push_back("Fz,kappa,gamma,Vx,P,Fx,mux,Kxk");
  while (std::getline(in, line)) {
    ++n;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);  // a BOM
    if (trim(line).empty()) continue;
    std::vector<std::string> cells;
    std::istringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(trim(cell));
    if (!line.empty() && line.back() == ',') cells.push_back("");
    if (!header) {
      if (line != "Fz,kappa,gamma,Vx,P" &&
          cells != std::vector<std::string>(kColumns, kColumns + 5))
        throw motomu::InputError(o.points, n, "",
                                 "expected the header 'Fz,kappa,gamma,Vx,P', got '" + line + "'");
      header = true;
      continue;
    }
    if (cells.size() != 5)
      throw motomu::InputError(o.points, n, "",
                               "expected 5 comma-separated values (Fz,kappa,gamma,Vx,P), got " +
                                   std::to_string(cells.size()));
    double v[5];
    for (int c = 0; c < 5; ++c) {
      if (!motomu::parseDecimalNumber(cells[c], &v[c]))
        throw motomu::InputError(o.points, n, kColumns[c],
                                 "expected a finite number in column " + std::to_string(c + 1) +
                                     ", got '" + cells[c] + "'");
      const std::string why = implausible(t, c, v[c]);
      if (!why.empty())
        throw motomu::InputError(o.points, n, kColumns[c],
                                 "column " + std::to_string(c + 1) + ": " + why);
    }
    const auto r = motomu::pureLongitudinalForce<double>(t, v[0], v[1], v[2], v[3], v[4]);
    char buf[512];
    std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g", v[0], v[1],
                  v[2], v[3], motomu::effectivePressure(t, v[4]), r.fx, r.mux, r.kxk);
    out.push_back(buf);
  }
  if (!header)
    throw motomu::InputError(o.points, 0, "",
                             "empty file: expected the header "
                             "'Fz,kappa,gamma,Vx,P'");
  // Print only after the whole file parsed: a bad row gives an error and no partial output.
  for (const std::string& l : out) std::printf("%s\n", l.c_str());
  return 0;
}

int runCurve(const Options& o, const motomu::MfTyre& t) {
  if (o.fz.size() != 1)
    throw motomu::InputError(kCommandLine, 0, "--fz", "--curve needs exactly one --fz value (N)");
  if (o.n < 2) throw motomu::InputError(kCommandLine, 0, "--n", "expected at least 2 points");
  requirePlausible(t, 1, o.kappa_min, "--kappa-min");
  requirePlausible(t, 1, o.kappa_max, "--kappa-max");
  if (!(o.kappa_max > o.kappa_min))
    throw motomu::InputError(kCommandLine, 0, "--kappa-max", "expected --kappa-max > --kappa-min");
  const double fz = o.fz[0];
  requirePlausible(t, 0, fz, "--fz");
  // mu = F_x / F_z is printed: a zero load has no friction coefficient.
  if (!(fz > 0)) throw motomu::InputError(kCommandLine, 0, "--fz", "expected a load > 0 N");
  requirePlausible(t, 2, o.gamma, "--gamma");
  requirePlausible(t, 3, o.vx, "--vx");
  requirePlausible(t, 4, o.pressure, "--pressure");
  motomu::SimplifiedMf s;
  double mu_max = 0;
  if (o.simplified) {
    s = motomu::SimplifiedMf::fromTyre(t);
    mu_max = motomu::peakFriction(t, fz, o.gamma);
  }
  std::printf(o.simplified ? "kappa,Fx,mu,Fx_simplified,mu_simplified\n" : "kappa,Fx,mu\n");
  for (int i = 0; i < o.n; ++i) {
    const double k = o.kappa_min + (o.kappa_max - o.kappa_min) * i / (o.n - 1);
    const double fx = motomu::pureLongitudinalForce<double>(t, fz, k, o.gamma, o.vx, o.pressure).fx;
    if (o.simplified) {
      const double fs = s.fx(fz, k, mu_max);
      std::printf("%.17g,%.17g,%.17g,%.17g,%.17g\n", k, fx, fx / fz, fs, fs / fz);
    } else {
      std::printf("%.17g,%.17g,%.17g\n", k, fx, fx / fz);
    }
  }
  return 0;
}

int runMismatch(const Options& o, const motomu::MfTyre& t) {
  std::vector<double> loads = o.fz;
  const double fz0 = t.fnomin * t.lfzo;
  if (loads.empty())
    for (double f : {0.5, 0.75, 1.0, 1.25, 1.5}) loads.push_back(f * fz0);
  for (double fz : loads) {
    requirePlausible(t, 0, fz, "--fz");
    if (!(fz > 0)) throw motomu::InputError(kCommandLine, 0, "--fz", "expected a load > 0 N");
  }
  std::printf("law,mu_max,Fz,max_abs_dFx,max_rel_to_peak,kappa_at_max\n");
  for (auto law : {motomu::SlipStiffnessLaw::kFull, motomu::SlipStiffnessLaw::kLinear,
                   motomu::SlipStiffnessLaw::kProportional}) {
    motomu::SimplifiedMfOptions so;
    so.stiffness_law = law;
    const motomu::SimplifiedMf s = motomu::SimplifiedMf::fromTyre(t, so);
    for (bool local : {true, false}) {
      for (double fz : loads) {
        const double mu = motomu::peakFriction(t, local ? fz : fz0);
        double worst = 0, at = 0;
        for (int i = -3000; i <= 3000; ++i) {
          const double k = i * 1e-4;
          const double d = std::abs(s.fx(fz, k, mu) -
                                    motomu::pureLongitudinalForce<double>(t, fz, k, 0.0, 10.0).fx);
          if (d > worst) worst = d, at = k;
        }
        const double peak = motomu::peakFriction(t, fz) * fz;
        if (!(peak > 0))
          throw motomu::InputError(t.source, 0, "PDX1",
                                   "--mismatch needs a positive peak force mu_x F_z at F_z = " +
                                       std::to_string(fz) + " N");
        std::printf("%s,%s,%.6g,%.6g,%.6g,%.4f\n", motomu::toString(law), local ? "local" : "fixed",
                    fz, worst, worst / peak, at);
      }
    }
  }
  return 0;
}

motomu::cli::CommandRegistrar reg(10, [](CLI::App& app) {
  auto* sub = app.add_subcommand(
      "tyre", "Evaluate the Magic Formula F_x0 of a .tir file (points, mu-kappa curve, mismatch)");
  auto opts = std::make_shared<Options>();
  sub->add_option("--tir", opts->tir, "TNO .tir property file")->required();
  auto* points = sub->add_option("--points", opts->points,
                                 "CSV with header Fz,kappa,gamma,Vx,P; prints Fz,...,P,Fx,mux,Kxk");
  auto* curve = sub->add_flag("--curve", opts->curve, "print kappa,Fx,mu for one load --fz");
  auto* mismatch = sub->add_flag("--mismatch", opts->mismatch,
                                 "tabulate max |dFx| of the simplified MF vs the full MF");
  points->excludes(curve)->excludes(mismatch);
  curve->excludes(mismatch);
  sub->add_option("--fz", opts->fz, "vertical load(s), N");
  sub->add_option("--kappa-min", opts->kappa_min, "curve: first slip")->capture_default_str();
  sub->add_option("--kappa-max", opts->kappa_max, "curve: last slip")->capture_default_str();
  sub->add_option("--n", opts->n, "curve: number of points")->capture_default_str();
  sub->add_option("--gamma", opts->gamma, "curve: camber, rad")->capture_default_str();
  sub->add_option("--vx", opts->vx, "curve: forward speed, m/s")->capture_default_str();
  sub->add_option("--pressure", opts->pressure, "curve: inflation pressure, Pa (0 = INFLPRES)")
      ->capture_default_str();
  sub->add_flag("--simplified", opts->simplified,
                "curve: add the simplified MF with mu_max = mu_x(Fz)");
  sub->add_option("--scale", opts->scales, "override a scaling factor, e.g. LMUX=0.7 (repeatable)");
  return std::function<int()>([opts] {
    const motomu::MfTyre t = loadTyre(*opts);
    if (!opts->points.empty()) return runPoints(*opts, t);
    if (opts->curve) return runCurve(*opts, t);
    if (opts->mismatch) return runMismatch(*opts, t);
    throw motomu::InputError(kCommandLine, 0, "",
                             "expected one of --points FILE, --curve or --mismatch");
  });
});

}  // namespace

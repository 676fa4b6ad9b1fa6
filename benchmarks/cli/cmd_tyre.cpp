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
#include "motomu/models/error.hpp"
#include "motomu/models/tyre.hpp"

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
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (value.empty() || end != value.c_str() + value.size())
      throw motomu::InputError(kCommandLine, 0, "--scale " + name,
                               "expected a number after '=', got '" + value + "'");
    try {
      t.setScaling(name, v);
    } catch (const std::invalid_argument& e) {
      throw motomu::InputError(kCommandLine, 0, "--scale " + name, e.what());
    }
  }
  return t;
}

const char* kColumns[] = {"Fz", "kappa", "gamma", "Vx", "P"};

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
      char* end = nullptr;
      v[c] = std::strtod(cells[c].c_str(), &end);
      if (cells[c].empty() || end != cells[c].c_str() + cells[c].size() || !std::isfinite(v[c]))
        throw motomu::InputError(o.points, n, kColumns[c],
                                 "expected a finite number in column " + std::to_string(c + 1) +
                                     ", got '" + cells[c] + "'");
    }
    if (v[4] < 0)
      throw motomu::InputError(o.points, n, "P",
                               "expected a pressure >= 0 Pa (0 = the file's INFLPRES) in column 5");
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
  if (!(o.kappa_max > o.kappa_min))
    throw motomu::InputError(kCommandLine, 0, "--kappa-max", "expected --kappa-max > --kappa-min");
  const double fz = o.fz[0];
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
        std::printf("%s,%s,%.6g,%.6g,%.6g,%.4f\n", motomu::toString(law), local ? "local" : "fixed",
                    fz, worst, worst / (motomu::peakFriction(t, fz) * fz), at);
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

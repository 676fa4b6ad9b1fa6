/// @file fuzz_mf.cpp
/// Magic Formula evaluation on parsed files: the input is a `.tir` text followed by 40 bytes
/// that choose 5 points (F_z in [0, 10 F'_z0], kappa in [-10, 10], gamma in [-1.5, 1.5] rad,
/// V_x in [-100, 100] m/s). For a tyre fromTir accepts, F_x0, mu_x and K_xk of the full MF and
/// F_x of the simplified MF (when fromTyre accepts the tyre) must be finite at every point:
/// the plausible ranges of the coefficients are meant to guarantee it.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "motomu/core/error.hpp"
#include "motomu/tyre/tyre.hpp"
#include "motomu/tyre/tyre_impl.hpp"

namespace {
constexpr size_t kPointBytes = 5 * 4 * 2;  // 5 points x 4 inputs x uint16

double unit(const uint8_t* p) { return (p[0] | (p[1] << 8)) / 65535.0; }

void requireFinite(double v) {
  if (!std::isfinite(v)) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < kPointBytes) return 0;
  const uint8_t* points = data + size - kPointBytes;
  const std::string text(reinterpret_cast<const char*>(data), size - kPointBytes);
  motomu::MfTyre tyre;
  try {
    tyre = motomu::MfTyre::fromTir(motomu::parseTirText(text, "fuzz.tir"));
  } catch (const motomu::InputError&) {
    return 0;
  }
  bool simplified_ok = true;
  motomu::SimplifiedMf simplified;
  try {
    simplified = motomu::SimplifiedMf::fromTyre(tyre);
  } catch (const motomu::InputError&) {
    simplified_ok = false;
  }
  const double fz0 = tyre.fnomin * tyre.lfzo;
  for (int i = 0; i < 5; ++i) {
    const uint8_t* p = points + 8 * i;
    const double fz = 10.0 * fz0 * unit(p);
    const double kappa = -10.0 + 20.0 * unit(p + 2);
    const double gamma = -1.5 + 3.0 * unit(p + 4);
    const double vx = -100.0 + 200.0 * unit(p + 6);
    const auto f = motomu::pureLongitudinalForce<double>(tyre, fz, kappa, gamma, vx);
    requireFinite(f.fx);
    requireFinite(f.mux);
    requireFinite(f.kxk);
    requireFinite(motomu::peakFriction(tyre, fz, gamma));
    if (simplified_ok) {
      requireFinite(simplified.fx(fz, kappa, 0.05 + unit(p + 2) * 2.0));
    }
  }
  return 0;
}

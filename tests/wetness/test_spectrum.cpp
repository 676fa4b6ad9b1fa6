/// Welch PSD: analytic cases (white noise level, Parseval, sine power), streaming invariance,
/// and scipy.signal.welch as an independent implementation.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "cli_runner.hpp"
#include "motomu/wetness/spectrum.hpp"

namespace mw = motomu::wetness;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::vector<double> sinePlusNoise(std::size_t n, double fs, double amp, double f0, double sigma,
                                  unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = amp * std::sin(2 * kPi * f0 * i / fs) + g(rng);
  return x;
}
}  // namespace

TEST(WetnessSpectrum, WhiteNoiseLevelAndParseval) {
  const double fs = 50000, sigma = 0.3;
  const auto x = sinePlusNoise(400000, fs, 0.0, 0.0, sigma, 1);
  mw::SegmentOptions o;
  o.segment = 1024;
  mw::WelchPsd w(o, fs);
  w.push(x.data(), x.size());
  const auto d = w.density();
  const auto f = w.frequencies();
  ASSERT_EQ(d.size(), 513u);
  EXPECT_DOUBLE_EQ(f[1], fs / 1024);
  double mean = 0, total = 0;
  for (std::size_t k = 1; k + 1 < d.size(); ++k) mean += d[k];
  mean /= static_cast<double>(d.size() - 2);
  for (double v : d) total += v * fs / 1024;
  // one-sided density of white noise: 2 sigma^2 / fs
  EXPECT_NEAR(mean / (2 * sigma * sigma / fs), 1.0, 0.01);
  EXPECT_NEAR(total / (sigma * sigma), 1.0, 0.01);
  EXPECT_EQ(w.segments(), (400000 - 1024) / 512 + 1);
}

TEST(WetnessSpectrum, SinePowerAndNoiseFloor) {
  const double fs = 50000, amp = 0.5, f0 = 6103.5, sigma = 0.01;
  const auto x = sinePlusNoise(200000, fs, amp, f0, sigma, 2);
  mw::SegmentOptions o;
  o.segment = 2048;
  mw::WelchPsd w(o, fs);
  w.push(x.data(), x.size());
  const auto d = w.density();
  const double df = fs / 2048;
  const auto k0 = static_cast<std::size_t>(std::lround(f0 / df));
  double peak = 0;
  for (std::size_t k = k0 - 6; k <= k0 + 6; ++k) peak += (d[k] - 2 * sigma * sigma / fs) * df;
  EXPECT_NEAR(peak / (amp * amp / 2), 1.0, 0.01);  // the sine's mean square A^2/2
  // far from the sine: the noise floor
  double floor = 0;
  for (std::size_t k = 50; k < 150; ++k) floor += d[k];
  EXPECT_NEAR(floor / 100 / (2 * sigma * sigma / fs), 1.0, 0.05);
  // the peak bin is the sine's
  std::size_t arg = 0;
  for (std::size_t k = 0; k < d.size(); ++k)
    if (d[k] > d[arg]) arg = k;
  EXPECT_LE(std::abs(static_cast<long>(arg) - static_cast<long>(k0)), 1);
}

TEST(WetnessSpectrum, BlockSizeDoesNotChangeTheEstimate) {
  const auto x = sinePlusNoise(30000, 50000, 0.2, 1234.0, 0.1, 3);
  mw::SegmentOptions o;
  o.segment = 500;
  o.overlap = 0.3;
  o.window = mw::WindowType::kHamming;
  mw::WelchPsd a(o, 50000), b(o, 50000);
  a.push(x.data(), x.size());
  for (std::size_t i = 0; i < x.size();) {
    const std::size_t n = std::min<std::size_t>(1 + (i * 7) % 333, x.size() - i);
    b.push(x.data() + i, n);
    i += n;
  }
  ASSERT_EQ(a.segments(), b.segments());
  const auto da = a.density(), db = b.density();
  for (std::size_t k = 0; k < da.size(); ++k) EXPECT_DOUBLE_EQ(da[k], db[k]);
}

TEST(WetnessSpectrum, NonFiniteSegmentsAreSkippedAndBadOptionsRejected) {
  auto x = sinePlusNoise(5120, 50000, 0.0, 0, 1.0, 4);
  x[100] = std::nan("");
  mw::SegmentOptions o;
  o.segment = 512;
  o.overlap = 0.0;
  mw::WelchPsd w(o, 50000);
  w.push(x.data(), x.size());
  EXPECT_EQ(w.segments(), 9u);
  EXPECT_EQ(w.skippedSegments(), 1u);
  for (double v : w.density()) EXPECT_TRUE(std::isfinite(v));
  mw::WelchPsd empty(o, 50000);
  EXPECT_THROW(empty.density(), std::logic_error);
  o.overlap = 1.0;
  EXPECT_THROW(mw::WelchPsd(o, 50000), std::invalid_argument);
  o.overlap = 0.5;
  o.segment = 4;
  EXPECT_THROW(mw::WelchPsd(o, 50000), std::invalid_argument);
  EXPECT_THROW(mw::windowFromString("kaiser"), std::invalid_argument);
}

TEST(WetnessSpectrum, MatchesScipyWelch) {
  const std::string py = MOTOMU_SYSTEM_PYTHON;
  if (!std::filesystem::exists(py)) GTEST_SKIP() << "no system python3 at " << py;
  if (std::system(("'" + py + "' -c 'import scipy.signal, numpy' 2>/dev/null").c_str()) != 0)
    GTEST_SKIP() << py << " lacks numpy/scipy (Debian python3-scipy)";
  const auto dir = motomu::test_support::testDir();
  const double fs = 48000;
  const auto x = sinePlusNoise(20000, fs, 0.7, 3000.0, 0.2, 5);
  {
    std::ofstream s(dir / "x.txt");
    s.precision(17);
    for (double v : x) s << v << "\n";
  }
  struct Case {
    std::size_t n;
    double overlap;
    mw::WindowType w;
    const char* name;
    mw::Detrend detrend;
    const char* detrend_name;
  };
  const Case cases[] = {
      {256, 0.5, mw::WindowType::kHann, "hann", mw::Detrend::kConstant, "'constant'"},
      {1000, 0.25, mw::WindowType::kHamming, "hamming", mw::Detrend::kNone, "False"},
      {333, 0.0, mw::WindowType::kRectangular, "boxcar", mw::Detrend::kConstant, "'constant'"}};
  // one interpreter for all cases (starting scipy dominates the test's time)
  std::ostringstream script;
  script << "import numpy as np, scipy.signal as s\n"
         << "x = np.loadtxt('" << (dir / "x.txt").string() << "')\n";
  for (std::size_t i = 0; i < 3; ++i) {
    const Case& c = cases[i];
    script << "f, p = s.welch(x, fs=" << fs << ", window='" << c.name << "', nperseg=" << c.n
           << ", noverlap=" << std::llround(c.overlap * c.n) << ", detrend=" << c.detrend_name
           << ", scaling='density', return_onesided=True)\n"
           << "np.savetxt('" << (dir / ("p" + std::to_string(i) + ".txt")).string()
           << "', np.c_[f, p], fmt='%.17g')\n";
  }
  std::ofstream(dir / "w.py") << script.str();
  ASSERT_EQ(std::system(("'" + py + "' '" + (dir / "w.py").string() + "'").c_str()), 0);
  for (std::size_t i = 0; i < 3; ++i) {
    const Case& c = cases[i];
    mw::SegmentOptions o;
    o.segment = c.n;
    o.overlap = c.overlap;
    o.window = c.w;
    o.detrend = c.detrend;
    mw::WelchPsd w(o, fs);
    w.push(x.data(), x.size());
    const auto d = w.density();
    const auto f = w.frequencies();
    const double peak = *std::max_element(d.begin(), d.end());
    std::ifstream in(dir / ("p" + std::to_string(i) + ".txt"));
    std::size_t k = 0;
    double fk, pk, worst = 0;
    while (in >> fk >> pk) {
      ASSERT_LT(k, d.size());
      EXPECT_NEAR(fk, f[k], 1e-9);
      // relative to the bin, with a floor of 1e-12 of the peak (rounding in deep leakage bins)
      worst = std::max(worst, std::abs(d[k] - pk) / (std::abs(pk) + 1e-12 * peak));
      ++k;
    }
    EXPECT_EQ(k, d.size()) << c.name;
    EXPECT_LT(worst, 1e-9) << c.name;
  }
}

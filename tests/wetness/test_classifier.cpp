/// Window band powers, signal statuses, the model file, training on simulated runs and the
/// streaming classifier (bounded memory over a long signal).
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <cmath>
#include <fstream>
#include <random>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/wetness/classifier.hpp"
#include "motomu/wetness/evaluation.hpp"
#include "motomu/wetness/signal_model.hpp"
#include "sanitizers.hpp"

namespace mw = motomu::wetness;

namespace {
constexpr double kPi = 3.14159265358979323846;

std::vector<mw::WindowFeatures> analyse(const std::vector<double>& x, double fs,
                                        std::vector<std::array<double, 2>> bands,
                                        mw::AnalysisOptions o = {}, double speed = 20) {
  mw::WindowAnalyzer a(o, fs, std::move(bands));
  std::vector<mw::WindowFeatures> out;
  a.push(x.data(), x.size(), speed, out);
  return out;
}

std::vector<double> noise(std::size_t n, double sigma, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, sigma);
  std::vector<double> x(n);
  for (double& v : x) v = g(rng);
  return x;
}

/// A small training suite: two speeds, one gear, dry and three heights.
mw::WetnessSuite smallSuite(mw::Mount mount) {
  mw::WetnessSuite s;
  s.name = "small";
  s.mount = mount;
  s.seeds = {1};
  s.speeds_kmh = {60, 100};
  s.gears = {4};
  s.segment_s = 2.5;
  s.water_mm = {0, 0.1, 0, 0.5, 0, 2.0};
  const std::string data = std::string(MOTOMU_DATA_DIR) + "/data/wetness/";
  s.sensor = mw::loadSensorParameters(data + "sensor.yaml");
  s.powertrain = mw::loadPowertrain(data + "sport_tourer_powertrain.yaml");
  return s;
}
}  // namespace

TEST(WetnessClassifier, WindowBandPowerOfWhiteNoiseAndTiming) {
  const double fs = 50000, sigma = 0.2;
  const auto x = noise(50000, sigma, 1);  // 1 s
  const auto w = analyse(x, fs, {{5000, 10000}, {0, 25000}});
  mw::AnalysisOptions o;
  // 500-sample segments, 250-sample hops: 20 per 0.1 s window, a result every 5 hops (25 ms)
  ASSERT_FALSE(w.empty());
  const double hop = 250 / fs;
  EXPECT_NEAR(w[0].t, (19 * 250 + 500) / fs, 1e-12);
  EXPECT_NEAR(w[1].t - w[0].t, 5 * hop, 1e-12);
  double b1 = 0, b2 = 0;
  for (const auto& f : w) {
    EXPECT_EQ(f.status, mw::SignalStatus::kOk);
    EXPECT_DOUBLE_EQ(f.speed_mps, 20);
    b1 += f.band_power_v2[0] / w.size(), b2 += f.band_power_v2[1] / w.size();
  }
  EXPECT_NEAR(b1 / (sigma * sigma * 5000 / 25000), 1.0, 0.03);
  EXPECT_NEAR(b2 / (sigma * sigma), 1.0, 0.03);
  EXPECT_THROW(analyse(x, fs, {{5000, 30000}}), std::invalid_argument);
}

TEST(WetnessClassifier, BadSignalsAreFlaggedNotClassified) {
  const double fs = 50000;
  auto x = noise(25000, 0.1, 2);
  x[12000] = std::numeric_limits<double>::infinity();
  bool non_finite = false;
  for (const auto& f : analyse(x, fs, {{3000, 12000}}))
    non_finite |= f.status == mw::SignalStatus::kNonFinite;
  EXPECT_TRUE(non_finite);
  for (const auto& f : analyse(std::vector<double>(25000, 0.25), fs, {{3000, 12000}}))
    EXPECT_EQ(f.status, mw::SignalStatus::kConstant);
  // a sine clipped at 80 % of its amplitude
  std::vector<double> c(25000);
  for (std::size_t i = 0; i < c.size(); ++i)
    c[i] = std::clamp(std::sin(2 * kPi * 900 * i / fs) + 0.01 * std::sin(i * 0.37), -0.8, 0.8);
  for (const auto& f : analyse(c, fs, {{3000, 12000}}))
    EXPECT_EQ(f.status, mw::SignalStatus::kClipped);
  // the same sine unclipped, and Gaussian noise quantised to 12 bits: no flag
  for (std::size_t i = 0; i < c.size(); ++i)
    c[i] = std::sin(2 * kPi * 900 * i / fs) + 0.01 * std::sin(i * 0.37);
  for (const auto& f : analyse(c, fs, {{3000, 12000}})) EXPECT_EQ(f.status, mw::SignalStatus::kOk);
  auto q = noise(25000, 0.05, 3);
  for (double& v : q) v = std::round(v * 2048) / 2048;
  for (const auto& f : analyse(q, fs, {{3000, 12000}})) EXPECT_EQ(f.status, mw::SignalStatus::kOk);
  // full scale of an integer recording
  mw::AnalysisOptions o;
  o.full_scale_v = 0.1;
  auto fsig = noise(25000, 0.04, 4);
  for (double& v : fsig) v = std::clamp(v, -0.1, 0.1);
  for (const auto& f : analyse(fsig, fs, {{3000, 12000}}, o))
    EXPECT_EQ(f.status, mw::SignalStatus::kClipped);
}

TEST(WetnessClassifier, TrainedModelSeparatesClassesAndRoundTrips) {
  const mw::WetnessSuite suite = smallSuite(mw::Mount::kFender);
  const mw::WetnessModel m = mw::trainOnSuite(suite, {});
  EXPECT_GT(m.band_lo_hz, 2000);  // above the engine band
  EXPECT_LE(m.band_hi_hz, 20000);
  for (std::size_t c = 0; c < mw::kRoadClasses; ++c) EXPECT_GT(m.classes[c].windows, 0u) << c;
  EXPECT_LT(m.classes[0].intercept_db + 10, m.classes[1].intercept_db);
  // decisions at the class laws
  for (std::size_t c = 0; c < mw::kRoadClasses; ++c) {
    const auto d = m.decide(m.classes[c].intercept_db, m.speed_ref_mps);
    EXPECT_EQ(static_cast<std::size_t>(d.road_class), c);
    EXPECT_GT(d.confidence, 0.5);
    EXPECT_GE(d.water_mm, mw::classLowerMm(d.road_class));
    EXPECT_LE(d.water_mm, mw::classUpperMm(d.road_class));
    // water of any class: 1 - P(dry); at least the class's own posterior on a water class
    if (c == 0) {
      EXPECT_NEAR(d.water_probability, 1.0 - d.confidence, 1e-12);
    } else {
      EXPECT_GE(d.water_probability, d.confidence);
      EXPECT_LE(d.water_probability, 1.0);
    }
  }
  // Between the dry and the damp law the posterior mass moves from dry to water.
  const double mid = 0.5 * (m.classes[0].intercept_db + m.classes[1].intercept_db);
  EXPECT_LT(m.decide(m.classes[0].intercept_db, m.speed_ref_mps).water_probability,
            m.decide(mid, m.speed_ref_mps).water_probability);
  EXPECT_EQ(m.decide(m.classes[0].intercept_db, 20).water_mm, 0.0);
  const auto dir = motomu::test_support::testDir();
  const std::string path = (dir / "m.yaml").string();
  m.writeYamlFile(path);
  const mw::WetnessModel r = mw::WetnessModel::fromYamlFile(path);
  EXPECT_NEAR(r.band_lo_hz, m.band_lo_hz, 1e-6);
  EXPECT_NEAR(r.classes[2].slope_db, m.classes[2].slope_db, 1e-6);
  EXPECT_NEAR(r.height_coeffs[1], m.height_coeffs[1], 1e-8);
  // held-out seed and speed: steady windows correct dry vs wet
  mw::WetnessSuite held = suite;
  held.seeds = {77};
  held.speeds_kmh = {80};
  held.gears = {3};
  held.water_mm = {0, 0.3, 0, 1.2};
  const mw::EvaluationResult e = mw::evaluateOnSuite(held, r);
  EXPECT_EQ(e.runs, 1u);
  EXPECT_GT(e.binary_windows, 100u);
  EXPECT_GT(e.binaryAccuracy(), 0.97);
  ASSERT_EQ(e.delays.size(), 2u);
  EXPECT_EQ(e.delays[0].transitions, 2u);
  EXPECT_EQ(e.delays[0].detected, 2u);
  EXPECT_LT(e.delays[0].max_s, 0.2);
  // a broken model file names the key
  std::ofstream(dir / "bad.yaml") << "format: motomu-wetness-model-1\nband_hz: [5, 1]\n";
  try {
    mw::WetnessModel::fromYamlFile((dir / "bad.yaml").string());
    FAIL();
  } catch (const motomu::InputError& ex) {
    EXPECT_NE(std::string(ex.what()).find("analysis"), std::string::npos) << ex.what();
  }
}

TEST(WetnessClassifier, StreamingClassifierRejectsLowRatesAndFlagsLowSpeed) {
  mw::WetnessModel m;
  m.classes[0] = {-80, 20, 2, 100};
  m.classes[2] = {-40, 30, 2, 100};
  m.speed_trained_lo_mps = 10, m.speed_trained_hi_mps = 35;
  EXPECT_THROW(mw::StreamingClassifier(m, 16000), std::invalid_argument);  // band to 12 kHz
  mw::StreamingClassifier c(m, 50000);
  const auto x = noise(20000, 1e-3, 5);
  std::vector<mw::WetnessEstimate> out;
  c.push(x.data(), x.size(), 3.0, out);
  ASSERT_FALSE(out.empty());
  for (const auto& e : out) {
    EXPECT_EQ(e.status, mw::SignalStatus::kLowSpeed);
    EXPECT_EQ(e.road_class, mw::RoadClass::kUnknown);
    EXPECT_EQ(e.confidence, 0.0);
  }
  out.clear();
  c.push(x.data(), x.size(), 60.0, out);  // the last windows hold only the new speed
  ASSERT_FALSE(out.empty());
  EXPECT_EQ(out.back().status, mw::SignalStatus::kSpeedOutOfRange);
  EXPECT_NE(out.back().road_class, mw::RoadClass::kUnknown);
  EXPECT_GT(out.back().confidence, 0.0);
}

TEST(WetnessClassifier, MemoryStaysFlatOverALongSignal) {
  if (motomu::test_support::kAddressSanitizer) {
    GTEST_SKIP() << "resident memory under AddressSanitizer includes its quarantine";
  }
  mw::WetnessModel m;
  m.classes[0] = {-80, 20, 2, 100};
  m.classes[2] = {-40, 30, 2, 100};
  m.speed_trained_lo_mps = 10, m.speed_trained_hi_mps = 35;
  mw::StreamingClassifier c(m, 50000);
  std::vector<double> block = noise(4096, 1e-3, 6);
  std::vector<mw::WetnessEstimate> out;
  out.reserve(64);
  auto rss = [] {
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return u.ru_maxrss;  // KiB
  };
  std::size_t windows = 0;
  long before = 0;
  // 10 minutes at 50 kHz (3e7 samples) in blocks: results stream out, nothing accumulates
  for (std::size_t b = 0; b < 30000000 / block.size(); ++b) {
    out.clear();
    c.push(block.data(), block.size(), 20.0, out);
    windows += out.size();
    if (b == 1000) before = rss();
  }
  EXPECT_NEAR(static_cast<double>(windows), 600.0 * 40, 50);
  EXPECT_LT(rss() - before, 1024);  // < 1 MiB growth after the first 80 s
  EXPECT_LE(out.capacity(), 64u);
}

// Found by fuzz_wetness_model: models the reader accepted but no classifier could be built
// from at any rate a recording may have (a band above 500 kHz; a band narrower than one
// frequency bin of the analysis segment, which StreamingClassifier refused with
// std::invalid_argument).
TEST(WetnessModelFile, BandsNoClassifierCanUseAreRefused) {
  std::ifstream in(std::string(MOTOMU_DATA_DIR) + "/data/wetness/fender.yaml");
  const std::string fender((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string band = "band_hz: [14500, 16500]";
  ASSERT_NE(fender.find(band), std::string::npos);
  auto withBand = [&](const std::string& b) {
    return std::string(fender).replace(fender.find(band), band.size(), "band_hz: " + b);
  };
  for (const std::string b : {"[14500, 516500]", "[14500.2, 14500.5]", "[14500, 14609]"}) {
    try {
      mw::WetnessModel::fromYamlText(withBand(b), "m.yaml");
      ADD_FAILURE() << b << " accepted";
    } catch (const motomu::InputError& e) {
      EXPECT_EQ(e.key(), "band_hz") << e.what();
      EXPECT_EQ(e.line(), 15) << e.what();
    }
  }
  // At the limits (500 kHz; 111 Hz wide, above 1.1 / segment_s = 110 Hz) the model is read and classifies.
  for (const std::string b : {"[14500, 500000]", "[14500, 14611]"}) {
    const mw::WetnessModel m = mw::WetnessModel::fromYamlText(withBand(b), "m.yaml");
    for (const double fs : {1000.0 * std::ceil(2.5 * m.band_hi_hz / 1000), 1e6}) {
      if (fs > 1e6 || fs / 2 < m.band_hi_hz) continue;
      mw::StreamingClassifier c(m, fs);
      const auto x = noise(static_cast<std::size_t>(0.15 * fs), 1e-3, 3);
      std::vector<mw::WetnessEstimate> out;
      c.push(x.data(), x.size(), 20.0, out);
      EXPECT_FALSE(out.empty()) << b << " at " << fs << " Hz";
    }
  }
}

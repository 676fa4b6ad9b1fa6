/// Signal model: shot-noise level of the droplet process through the membrane against the
/// analytic PSD, engine orders at the firing frequency, trends per mount, determinism, files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "cli_runner.hpp"
#include "motomu/core/error.hpp"
#include "motomu/wetness/signal_model.hpp"
#include "motomu/wetness/spectrum.hpp"

namespace mw = motomu::wetness;

namespace {
constexpr double kPi = 3.14159265358979323846;

mw::SensorParameters quietSensor() {
  mw::SensorParameters s;
  s.membrane.electronic_noise_v = 0;
  s.road.rms_m_s2 = 0;
  s.fender.engine_gain = 0;
  s.engine_plate.engine_gain = 0;
  s.variation = {0, 0, 0, 0};
  return s;
}

mw::Powertrain powertrain() {
  mw::Powertrain p;
  p.gear_ratios = {2.8, 2.0, 1.6, 1.35, 1.17, 1.04};
  return p;
}

mw::Track constantTrack(double seconds, double water_mm, double kmh, int gear) {
  mw::Track t;
  t.segments.push_back({seconds, water_mm, kmh / 3.6, kmh / 3.6, gear});
  return t;
}

std::vector<double> simulate(const mw::Track& t, const mw::SensorParameters& s,
                             const mw::Powertrain& p, mw::Mount m, std::uint64_t seed) {
  mw::SignalSimulator sim(t, s, p, m, seed);
  std::vector<double> x(sim.totalSamples());
  std::size_t done = 0, n;
  while ((n = sim.generate(x.data() + done, std::min<std::size_t>(4096, x.size() - done))) > 0)
    done += n;
  EXPECT_EQ(done, x.size());
  return x;
}

std::vector<double> psd(const std::vector<double>& x, double fs, std::size_t seg = 1024) {
  mw::SegmentOptions o;
  o.segment = seg;
  mw::WelchPsd w(o, fs);
  w.push(x.data(), x.size());
  return w.density();
}

double bandPower(const std::vector<double>& d, double fs, std::size_t seg, double lo, double hi) {
  double p = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const double f = k * fs / seg;
    if (f >= lo && f < hi) p += d[k] * fs / seg;
  }
  return p;
}
}  // namespace

TEST(WetnessSignalModel, DropletShotNoiseMatchesTheAnalyticSpectrum) {
  // Poisson impulses of rate lambda and E[I^2] through H(f): S(f) = 2 lambda E[I^2] |H(f)|^2,
  // |H|^2 = S^2 / ((1 - r^2)^2 + (2 zeta r)^2), r = f / f_ref.
  // narrow droplet sizes: the sample mean of d^6 converges (log-normal tails are heavy)
  mw::SensorParameters s = quietSensor();
  s.spray.droplet_log_spread = 0.05;
  const mw::Powertrain p = powertrain();
  const double h = 0.5, v = 80 / 3.6, fs = 50000;
  const auto x = simulate(constantTrack(8, h, 80, 4), s, p, mw::Mount::kFender, 7);
  const auto d = psd(x, fs);
  const auto& sp = s.spray;
  const double sl = sp.droplet_log_spread, dm = sp.droplet_diameter_m;
  const double vol = kPi / 6 * std::pow(dm, 3) * std::exp(4.5 * sl * sl);
  const double lambda = s.fender.capture_fraction * sp.contact_width_m * v * h * 1e-3 / vol;
  const double c = sp.water_density_kg_m3 * kPi / 6 * sp.impact_speed_ratio * v;
  const double ei2 = c * c * std::pow(dm, 6) * std::exp(18 * sl * sl);
  const auto& m = s.membrane;
  double worst = 0;
  for (double f : {500.0, 1000.0, 2000.0, 4000.0, 10000.0}) {
    const double r = f / m.resonance_hz;
    const double h2 = m.sensitivity_v_per_n * m.sensitivity_v_per_n /
                      ((1 - r * r) * (1 - r * r) + 4 * m.damping_ratio * m.damping_ratio * r * r);
    const double expect = 2 * lambda * ei2 * h2;
    // mean over +-5 bins around f
    const auto k0 = static_cast<std::size_t>(std::lround(f / (fs / 1024)));
    double got = 0;
    for (std::size_t k = k0 - 5; k <= k0 + 5; ++k) got += d[k] / 11;
    worst = std::max(worst, std::abs(got / expect - 1));
    EXPECT_NEAR(got / expect, 1.0, 0.15) << "f = " << f;
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
}

TEST(WetnessSignalModel, EngineOrdersSitAtTheFiringFrequency) {
  mw::SensorParameters s = quietSensor();
  s.engine_plate.engine_gain = 1;
  s.engine_plate.capture_fraction = 0;
  mw::Powertrain p = powertrain();
  p.engine.broadband_rms = 0;
  p.engine.other_order_amplitude = 0;
  const double fs = 50000, kmh = 80;
  const auto x = simulate(constantTrack(4, 0, kmh, 4), s, p, mw::Mount::kEnginePlate, 1);
  const auto d = psd(x, fs, 8192);
  const double rpm = p.engineRpm(kmh / 3.6, 4);
  EXPECT_NEAR(rpm, 22.2222 / 0.299 * 2.8 * 1.35 * 1.6 * 60 / (2 * kPi), 1.0);
  const double firing = rpm / 60 * p.engine.cylinders / 2;  // four-stroke
  std::size_t arg = 1;
  for (std::size_t k = 1; k < d.size(); ++k)
    if (d[k] > d[arg]) arg = k;
  EXPECT_NEAR(arg * fs / 8192, firing, fs / 8192);
}

TEST(WetnessSignalModel, BandPowerGrowsWithWaterAndTheEngineDominatesThePlate) {
  const mw::SensorParameters s =  // shipped, all sources on
      mw::loadSensorParameters(std::string(MOTOMU_DATA_DIR) + "/data/wetness/sensor.yaml");
  const mw::Powertrain p = powertrain();
  const double fs = 50000;
  double prev = 0;
  for (double h : {0.0, 0.1, 0.3, 1.0, 3.0}) {
    const auto d = psd(simulate(constantTrack(1.5, h, 80, 4), s, p, mw::Mount::kFender, 11), fs);
    const double b = bandPower(d, fs, 1024, 5000, 15000);
    EXPECT_GT(b, prev * 1.5) << "h = " << h;
    prev = b;
  }
  // dry: the engine plate's low band is far louder than the fender's
  const auto df = psd(simulate(constantTrack(1.5, 0, 100, 2), s, p, mw::Mount::kFender, 3), fs);
  const auto de =
      psd(simulate(constantTrack(1.5, 0, 100, 2), s, p, mw::Mount::kEnginePlate, 3), fs);
  EXPECT_GT(bandPower(de, fs, 1024, 0, 2000), 10 * bandPower(df, fs, 1024, 0, 2000));
  // at a low water height little reaches the plate (exposure), so the wet/dry contrast is smaller
  const auto wf = psd(simulate(constantTrack(1.5, 0.2, 100, 2), s, p, mw::Mount::kFender, 3), fs);
  const auto we =
      psd(simulate(constantTrack(1.5, 0.2, 100, 2), s, p, mw::Mount::kEnginePlate, 3), fs);
  const double cf = bandPower(wf, fs, 1024, 8000, 14000) / bandPower(df, fs, 1024, 8000, 14000);
  const double ce = bandPower(we, fs, 1024, 8000, 14000) / bandPower(de, fs, 1024, 8000, 14000);
  EXPECT_GT(cf, 5 * ce);
}

TEST(WetnessSignalModel, SeedDeterminesTheSignalAndBlocksDoNot) {
  const mw::SensorParameters s;
  const mw::Powertrain p = powertrain();
  const mw::Track t = constantTrack(0.2, 0.5, 60, 3);
  const auto a = simulate(t, s, p, mw::Mount::kFender, 5);
  mw::SignalSimulator sim(t, s, p, mw::Mount::kFender, 5);
  std::vector<double> b(sim.totalSamples());
  for (std::size_t i = 0; i < b.size(); ++i) ASSERT_EQ(sim.generate(&b[i], 1), 1u);
  EXPECT_EQ(sim.generate(b.data(), 10), 0u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, simulate(t, s, p, mw::Mount::kFender, 6));
  for (double v : a) ASSERT_TRUE(std::isfinite(v));
}

TEST(WetnessSignalModel, TreadWaterRisesFastAndDriesOverRevolutions) {
  const mw::SensorParameters s;
  const mw::Powertrain p = powertrain();
  mw::Track t;
  t.segments = {{0.5, 2.0, 80 / 3.6, 80 / 3.6, 4}, {1.0, 0.0, 80 / 3.6, 80 / 3.6, 4}};
  mw::SignalSimulator sim(t, s, p, mw::Mount::kFender, 1);
  std::vector<double> buf(2500);  // 50 ms
  sim.generate(buf.data(), buf.size());
  EXPECT_NEAR(sim.treadWaterMm(), 2.0, 0.01);
  while (sim.samplesDone() < 25000) sim.generate(buf.data(), buf.size());
  // off the water: at most the tread capacity, decaying with 2 revolutions
  sim.generate(buf.data(), buf.size());
  const double tau = 2 * 2 * kPi * p.rear_wheel_radius_m / (80 / 3.6);
  EXPECT_NEAR(sim.treadWaterMm(), s.spray.tread_capacity_mm * std::exp(-0.05 / tau), 0.01);
}

TEST(WetnessSignalModel, FilesAreStrict) {
  const auto dir = motomu::test_support::testDir();
  const std::string data = std::string(MOTOMU_DATA_DIR) + "/data/wetness/";
  EXPECT_NO_THROW(mw::loadSensorParameters(data + "sensor.yaml"));
  const mw::Powertrain p = mw::loadPowertrain(data + "sport_tourer_powertrain.yaml");
  EXPECT_DOUBLE_EQ(p.rear_wheel_radius_m, 0.299);  // from data/bikes/sport_tourer.yaml
  EXPECT_EQ(p.gear_ratios.size(), 6u);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  try {
    mw::loadSensorParameters(write("s.yaml", "membrane: {resonance_hz: 1e4, dampin: 0.1}\n"));
    FAIL();
  } catch (const motomu::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("membrane.dampin"), std::string::npos) << e.what();
  }
  try {
    mw::loadTrackFile(write("t.yaml", "segments:\n  - {duration_s: 1, water_mm: 0.5}\n"));
    FAIL();
  } catch (const motomu::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("speed_kmh"), std::string::npos) << e.what();
  }
  try {
    mw::loadTrackFile(write("t2.yaml",
                            "segments:\n  - {duration_s: 1, water_mm: -1, "
                            "speed_kmh: 80, gear: 4}\n"));
    FAIL();
  } catch (const motomu::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("water_mm"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(":2"), std::string::npos) << e.what();
  }
  // 200 km/h in first gear is beyond the red line
  EXPECT_THROW(mw::loadTrackFile(write("t3.yaml",
                                       "segments:\n  - {duration_s: 1, water_mm: 0, "
                                       "speed_kmh: 200, gear: 1}\n")),
               motomu::InputError);
  const mw::TrackFile tf = mw::loadTrackFile(
      write("t4.yaml",
            "segments:\n  - {length_m: 100, water_mm: 0, speed_kmh: [36, 72], gear: 3}\n"
            "  - {duration_s: 2, water_mm: 1}\n"));
  EXPECT_NEAR(tf.track.segments[0].duration_s, 100 / 15.0, 1e-9);  // mean speed 15 m/s
  EXPECT_DOUBLE_EQ(tf.track.segments[1].speed_start_mps, 20.0);    // carried over
  EXPECT_EQ(tf.track.segments[1].gear, 3);
  EXPECT_EQ(tf.track.transitions(), std::vector<double>{100 / 15.0});
}

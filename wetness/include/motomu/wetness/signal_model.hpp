#pragma once
/// @file signal_model.hpp
/// Voltage of a piezo-electric wetness sensor on a motorcycle: droplet impacts of the water the
/// front tyre sprays (a Poisson process), the engine's vibration (crank orders and broadband)
/// and the road's vibration through the mount, all exciting the membrane's damped resonance,
/// plus electronic noise. Every parameter and its source: docs/wetness.md.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace motomu::wetness {

/// Where the sensor sits (the two positions of the study's Fig. 3).
enum class Mount { kFender, kEnginePlate };
const char* toString(Mount m);
/// "fender" or "engine" / "engine_plate"; @throws std::invalid_argument otherwise.
Mount mountFromString(const std::string& s);

/// The membrane: a damped single-degree-of-freedom resonator whose deflection the piezo element
/// turns into a voltage. Input force F (N), output voltage u (V):
///   H(s) = S w0^2 / (s^2 + 2 zeta w0 s + w0^2),  w0 = 2 pi f_ref.
struct MembraneParameters {
  double resonance_hz = 10000.0;       ///< f_ref, Hz
  double damping_ratio = 0.1;          ///< zeta, -
  double sensitivity_v_per_n = 2.0;    ///< S, static voltage per force, V/N
  double effective_mass_kg = 2.0e-3;   ///< m_eff: base acceleration a acts as force m_eff a, kg
  double electronic_noise_v = 1.0e-3;  ///< white noise of the amplifier/ADC, V rms over 0..fs/2
};

/// Water picked up and sprayed by the front tyre. Volume flux Q = w v h_t (m^3/s), with the
/// tread water film h_t following the road's water height h with a first-order lag (fast when
/// wetting, slow when drying: the tread keeps spinning water off for a few revolutions).
struct SprayParameters {
  double contact_width_m = 0.10;       ///< w, width of the front tyre's wet track, m
  double droplet_diameter_m = 0.5e-3;  ///< median droplet diameter, m
  double droplet_log_spread = 0.4;     ///< standard deviation of ln(d), -
  double impact_speed_ratio = 0.5;     ///< droplet impact speed / vehicle speed, -
  double wetting_time_s = 0.005;       ///< lag of h_t when h rises, s
  double drying_revolutions = 2.0;     ///< lag of h_t when h falls, in wheel revolutions
  /// Water the tread grooves carry off a wet patch (film equivalent): when h falls, h_t first
  /// drops to max(h, this) and then decays with the drying lag, mm.
  double tread_capacity_mm = 0.3;
  double water_density_kg_m3 = 1000.0;  ///< rho_w, kg/m^3
};

/// Per-mount coupling (field order: capture, exposure half height, exponent, engine, road). Droplet
/// rate on the sensor
///   lambda = c * eta(h_t) * Q / V_d,  eta(h) = h^n / (h^n + h_half^n)  (eta = 1 if h_half = 0),
/// engine and road vibration scaled by their gains.
struct MountParameters {
  double capture_fraction = 1.0e-3;  ///< c, fraction of the spray volume that hits the sensor
  double exposure_half_mm = 0.0;     ///< h_half, water height at which half the spray arrives
  double exposure_exponent = 2.0;    ///< n, -
  double engine_gain = 1.0;          ///< scale of the engine vibration at this mount, -
  double road_gain = 1.0;            ///< scale of the road vibration at this mount, -
};

/// Engine vibration at the engine plate (gain 1): four-stroke crank half-orders
/// a_k sin(k/2 theta + phi_k), theta the crank angle, and broadband mechanical/combustion noise
/// (white noise through a second-order low-pass), both scaled by (rpm / rpm_ref)^p.
struct EngineParameters {
  int cylinders = 4;                    ///< firing order = cylinders / 2 per crank revolution
  double idle_rpm = 1100.0;             ///< below: the run is rejected (engine would stall)
  double max_rpm = 11000.0;             ///< above: the run is rejected (beyond the red line)
  double rpm_ref = 5000.0;              ///< reference engine speed of the amplitudes, rpm
  double rpm_exponent = 2.0;            ///< p: inertial forces grow with rpm^2, -
  double firing_order_amplitude = 4.0;  ///< a of the first firing order at rpm_ref, m/s^2
  double other_order_amplitude = 1.0;   ///< a of the first non-firing half order, m/s^2
  int half_orders = 24;                 ///< crank half-orders synthesised (k = 1..N)
  double broadband_rms = 10.0;          ///< rms of the broadband part at rpm_ref, m/s^2
  double broadband_corner_hz = 2500.0;  ///< corner of its second-order low-pass, Hz
};

/// Vibration the tyre-road contact sends through the frame: white noise through a second-order
/// low-pass, rms scaled by (v / v_ref)^q.
struct RoadParameters {
  double rms_m_s2 = 10.0;        ///< rms at v_ref, m/s^2
  double speed_ref_mps = 22.22;  ///< v_ref, m/s
  double speed_exponent = 1.5;   ///< q, -
  double corner_hz = 2000.0;     ///< corner of the low-pass, Hz
};

/// Random differences between runs (other road surface, sensor and engine samples), drawn from
/// the run's seed: log-normal factors with these standard deviations in dB (or relative).
struct RunVariation {
  double road_level_db = 2.0;      ///< road vibration level, dB
  double engine_level_db = 2.0;    ///< engine vibration level, dB
  double droplet_size_rel = 0.10;  ///< median droplet diameter, relative
  double sensitivity_db = 0.5;     ///< sensor sensitivity, dB
};

/// Everything about the sensor and the spray (one file, data/wetness/sensor.yaml).
struct SensorParameters {
  MembraneParameters membrane;
  SprayParameters spray;
  /// Defaults: as data/wetness/sensor.yaml.
  MountParameters fender{1.0e-3, 0.0, 2.0, 0.1, 1.0};
  MountParameters engine_plate{2.0e-3, 0.5, 2.0, 1.0, 1.0};
  RoadParameters road;
  RunVariation variation;
  const MountParameters& mount(Mount m) const {
    return m == Mount::kFender ? fender : engine_plate;
  }
  /// @throws std::invalid_argument for a non-physical value (names the field).
  void validate() const;
};

/// Gear ratios and engine of the bike (data/wetness/*_powertrain.yaml).
struct Powertrain {
  std::string name;
  double primary_ratio = 1.6;                                        ///< crank / gearbox input
  std::vector<double> gear_ratios{2.8, 2.0, 1.6, 1.35, 1.17, 1.04};  ///< gear 1 first
  double final_ratio = 2.8;            ///< gearbox output / rear wheel
  double rear_wheel_radius_m = 0.299;  ///< rolling radius r_2, m (from the bike file)
  EngineParameters engine;
  /// Engine speed, rpm = v / r_2 * i_final * i_gear * i_primary * 60 / (2 pi).
  /// @throws std::invalid_argument for a gear outside 1..gear_ratios.size().
  double engineRpm(double speed_mps, int gear) const;
  void validate() const;
};

/// One piece of road: water height and a speed ramp over a duration (or a length).
struct TrackSegment {
  double duration_s = 0.0;
  double water_mm = 0.0;
  double speed_start_mps = 0.0;
  double speed_end_mps = 0.0;
  int gear = 0;
};

/// The road under the front tyre over time.
/// Most samples a track may have (about 5.5 h at 50 kHz; a 32-bit float WAV holds at most
/// 2^30 - 1 samples). loadTrackFile refuses a longer track naming the segment that crosses it.
constexpr double kMaxTrackSamples = 1e9;

struct Track {
  std::string name;
  double sample_rate_hz = 50000.0;
  double truth_rate_hz = 40.0;  ///< rows per second of TRUTH.csv
  std::vector<TrackSegment> segments;

  struct State {
    double water_mm, speed_mps;
    int gear;
    std::size_t segment;
  };
  double duration() const;
  /// Road state at time t (clamped to the track).
  State stateAt(double t) const;
  /// Start times of the segments whose water height differs from the previous one's.
  std::vector<double> transitions() const;
  void validate(const Powertrain& p) const;
};

/// Reads the strict YAML files (unknown keys, wrong types, out-of-range values: InputError with
/// file, line and key).
SensorParameters loadSensorParameters(const std::string& path);
Powertrain loadPowertrain(const std::string& path);
/// A track file; `sensor` and `powertrain` keys (paths relative to it) default to the shipped
/// data/wetness/sensor.yaml and data/wetness/sport_tourer_powertrain.yaml.
struct TrackFile {
  Track track;
  SensorParameters sensor;
  Powertrain powertrain;
  std::string sensor_path, powertrain_path;
};
TrackFile loadTrackFile(const std::string& path);
/// Where the shipped data lives: motomu::dataDir() (core/data_dir.hpp).
std::string shippedDataDir();

/// Generates the sensor voltage block by block (memory independent of the track length).
class SignalSimulator {
 public:
  SignalSimulator(const Track& track, const SensorParameters& sensor, const Powertrain& powertrain,
                  Mount mount, std::uint64_t seed);
  ~SignalSimulator();
  SignalSimulator(SignalSimulator&&) noexcept;
  SignalSimulator& operator=(SignalSimulator&&) noexcept;

  double sampleRate() const;
  std::size_t totalSamples() const;
  std::size_t samplesDone() const;
  /// Writes up to n samples (V); returns how many (0 at the end of the track).
  std::size_t generate(double* out, std::size_t n);
  /// Tread water film h_t of the last generated sample, mm.
  double treadWaterMm() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace motomu::wetness

/// @file signal_io.cpp
/// WAV (libsndfile) and CSV recordings, block-wise; speed and truth traces, forward-only.
#include "motomu/wetness/signal_io.hpp"

#include <sndfile.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "motomu/core/error.hpp"
#include "motomu/core/output_file.hpp"
#include "motomu/wetness/classifier.hpp"

namespace motomu::wetness {

namespace {
std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
bool endsWith(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && lower(s.substr(s.size() - e.size())) == e;
}
std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}
void splitCsv(const std::string& line, std::vector<std::string>& cells) {
  cells.clear();
  std::size_t start = 0;
  while (true) {
    const std::size_t c = line.find(',', start);
    cells.push_back(
        trim(line.substr(start, c == std::string::npos ? std::string::npos : c - start)));
    if (c == std::string::npos) break;
    start = c + 1;
  }
}
/// A number; "nan"/"inf" parse (they are flagged later, not rejected here).
bool parseNumber(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

/// Line-wise CSV reading with a header; columns found by name.
class CsvStream {
 public:
  CsvStream(const std::string& path, const std::vector<std::string>& required) : path_(path) {
    in_.open(path, std::ios::binary);
    if (!in_) throw InputError(path, 0, "", "cannot open the file");
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      // A UTF-8 byte-order mark (spreadsheet exports) is dropped, as the log reader does.
      if (line_ == 1 && line.compare(0, 3, "\xEF\xBB\xBF") == 0) line.erase(0, 3);
      if (!trim(line).empty() && trim(line)[0] != '#') break;
    }
    if (trim(line).empty())
      throw InputError(path, 0, "", "empty file: expected a header with columns " + join(required));
    splitCsv(line, header_);
    for (const auto& r : required) {
      const auto it = std::find(header_.begin(), header_.end(), r);
      if (it == header_.end())
        throw InputError(
            path, line_, "",
            "expected a header with columns " + join(required) + ", got '" + trim(line) + "'");
      index_.push_back(static_cast<std::size_t>(it - header_.begin()));
    }
  }
  /// Next data row's required columns; false at the end. @throws InputError on a bad row.
  bool next(std::vector<double>& values, bool allow_nonfinite_last = false) {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_;
      if (trim(line).empty()) continue;
      splitCsv(line, cells_);
      if (cells_.size() != header_.size())
        throw InputError(path_, line_, "",
                         "expected " + std::to_string(header_.size()) +
                             " comma-separated values, "
                             "got " +
                             std::to_string(cells_.size()));
      values.resize(index_.size());
      for (std::size_t k = 0; k < index_.size(); ++k) {
        const std::string& c = cells_[index_[k]];
        const bool last = k + 1 == index_.size();
        if (!parseNumber(c, values[k]) ||
            (!std::isfinite(values[k]) && !(allow_nonfinite_last && last)))
          throw InputError(path_, line_, header_[index_[k]],
                           "expected a " +
                               std::string(allow_nonfinite_last && last ? "" : "finite ") +
                               "number, got '" + c + "'");
      }
      return true;
    }
    return false;
  }
  int line() const { return line_; }
  const std::string& path() const { return path_; }

 private:
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
    return "'" + s + "'";
  }
  std::string path_;
  std::ifstream in_;
  int line_ = 0;
  std::vector<std::string> header_, cells_;
  std::vector<std::size_t> index_;
};
}  // namespace

SignalFormat signalFormatFromPath(const std::string& path) {
  if (endsWith(path, ".wav")) return SignalFormat::kWavFloat;
  if (endsWith(path, ".csv")) return SignalFormat::kCsv;
  throw InputError(path, 0, "", "expected a signal file ending in .wav or .csv");
}

// --------------------------------------------------------------------------------------------

struct SignalReader::Impl {
  std::string path;
  double scale = 1;
  double fs = 0;
  std::size_t pos = 0;
  std::size_t count_bound = 0;
  // WAV
  SNDFILE* snd = nullptr;
  int channels = 1;
  bool integer = false;
  std::vector<double> frames;
  // CSV
  std::unique_ptr<CsvStream> csv;
  std::vector<double> row;
  double t_prev = 0, dt = 0;
  bool have_pending = false;
  double pending_t = 0, pending_v = 0;
};

SignalReader::SignalReader(const std::string& path, double volts_per_unit)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path, s.scale = volts_per_unit;
  if (!(volts_per_unit >= kMinVoltsPerUnit && volts_per_unit <= kMaxVoltsPerUnit)) {
    std::ostringstream m;
    m << "expected a scale in [" << kMinVoltsPerUnit << ", " << kMaxVoltsPerUnit
      << "] V per unit, got " << volts_per_unit;
    throw InputError("command line", 0, "--volts-per-unit", m.str());
  }
  if (endsWith(path, ".csv")) {
    s.csv = std::make_unique<CsvStream>(path, std::vector<std::string>{"t", "voltage"});
    std::vector<double> a, b;
    if (!s.csv->next(a, true) || !s.csv->next(b, true))
      throw InputError(path, s.csv->line(), "", "expected at least two samples (rows t,voltage)");
    s.dt = b[0] - a[0];
    if (!(s.dt > 0))
      throw InputError(path, s.csv->line(), "t", "expected increasing times (uniform sampling)");
    s.fs = 1.0 / s.dt;
    if (!(s.fs >= kMinSampleRateHz && s.fs <= kMaxSampleRateHz)) {
      std::ostringstream m;
      m << "expected a sample rate in [" << kMinSampleRateHz << ", " << kMaxSampleRateHz
        << "] Hz (a step of 1e-6 to 1e-3 s), got a step of " << s.dt << " s";
      throw InputError(path, s.csv->line(), "t", m.str());
    }
    struct stat st {};
    s.count_bound = ::stat(path.c_str(), &st) == 0 ? static_cast<std::size_t>(st.st_size) / 4 : 0;
    // keep the two rows: served first
    s.frames = {a[1], b[1]};
    s.t_prev = b[0];
    return;
  }
  SF_INFO info{};
  s.snd = sf_open(path.c_str(), SFM_READ, &info);
  if (!s.snd)
    throw InputError(
        path, 0, "",
        std::string("cannot read as a sound file (expected WAV or a CSV t,voltage): ") +
            sf_strerror(nullptr));
  s.fs = info.samplerate;
  s.channels = info.channels;
  s.count_bound = info.frames > 0 ? static_cast<std::size_t>(info.frames) : 0;
  const int sub = info.format & SF_FORMAT_SUBMASK;
  s.integer = sub == SF_FORMAT_PCM_16 || sub == SF_FORMAT_PCM_24 || sub == SF_FORMAT_PCM_32 ||
              sub == SF_FORMAT_PCM_S8 || sub == SF_FORMAT_PCM_U8;
  if (!(s.fs >= kMinSampleRateHz && s.fs <= kMaxSampleRateHz)) {
    sf_close(s.snd);
    s.snd = nullptr;
    throw InputError(
        path, 0, "",
        "expected a sample rate in [1000, 1e6] Hz, got " + std::to_string(info.samplerate) + " Hz");
  }
  // A chunk longer than the file (a copy cut short): libsndfile reads what is there and says
  // so in its log ("data : N (should be M)").
  char log[4096] = {};
  sf_command(s.snd, SFC_GET_LOG_INFO, log, sizeof log);
  if (std::string(log).find("(should be ") != std::string::npos) {
    sf_close(s.snd);
    s.snd = nullptr;
    throw InputError(path, 0, "",
                     "a chunk is longer than the file (the recording was cut short): expected "
                     "a complete WAV");
  }
}

SignalReader::~SignalReader() {
  if (impl_ && impl_->snd) sf_close(impl_->snd);
}

double SignalReader::sampleRate() const { return impl_->fs; }
const std::string& SignalReader::path() const { return impl_->path; }
std::size_t SignalReader::position() const { return impl_->pos; }
std::size_t SignalReader::sampleCountBound() const { return impl_->count_bound; }
bool SignalReader::hasFullScale() const { return impl_->integer; }
double SignalReader::fullScaleV() const { return impl_->integer ? impl_->scale : 0.0; }

std::size_t SignalReader::read(double* out, std::size_t n) {
  Impl& s = *impl_;
  std::size_t got = 0;
  if (s.csv) {
    while (got < n && !s.frames.empty()) {  // the two rows read for the rate
      out[got++] = s.frames.front() * s.scale;
      s.frames.erase(s.frames.begin());
    }
    while (got < n && s.csv->next(s.row, true)) {
      const double step = s.row[0] - s.t_prev;
      if (std::abs(step - s.dt) > 0.01 * s.dt)
        throw InputError(s.path, s.csv->line(), "t",
                         "expected uniform sampling every " + std::to_string(s.dt) +
                             " s (from the first two rows), got a step of " + std::to_string(step) +
                             " s");
      s.t_prev = s.row[0];
      out[got++] = s.row[1] * s.scale;
    }
  } else {
    if (s.frames.size() < n * static_cast<std::size_t>(s.channels))
      s.frames.resize(n * static_cast<std::size_t>(s.channels));
    const sf_count_t r = sf_readf_double(s.snd, s.frames.data(), static_cast<sf_count_t>(n));
    if (r < 0) throw InputError(s.path, 0, "", "read error");
    got = static_cast<std::size_t>(r);
    for (std::size_t i = 0; i < got; ++i)
      out[i] = s.frames[i * static_cast<std::size_t>(s.channels)] * s.scale;
  }
  // Out of any sensor's range (a wrong --volts-per-unit, a corrupt file): flagged as non-finite.
  for (std::size_t i = 0; i < got; ++i)
    if (!(std::abs(out[i]) <= kMaxSampleV)) out[i] = std::numeric_limits<double>::quiet_NaN();
  s.pos += got;
  return got;
}

// --------------------------------------------------------------------------------------------

struct SignalWriter::Impl {
  std::string path;
  double fs;
  // The recording goes to a temporary beside the path, renamed by close() (output_file.hpp).
  std::unique_ptr<OutputFile> out;
  SNDFILE* snd = nullptr;
  bool csv = false;
  std::size_t pos = 0;
  std::vector<float> buf;
};

namespace {
// libsndfile's virtual I/O on the OutputFile's descriptor: its writes are checked and their
// errors recorded like the stream's.
sf_count_t vioLength(void* user) {
  struct stat st {};
  return ::fstat(static_cast<OutputFile*>(user)->descriptor(), &st) == 0 ? st.st_size : -1;
}
sf_count_t vioSeek(sf_count_t offset, int whence, void* user) {
  return ::lseek(static_cast<OutputFile*>(user)->descriptor(), offset, whence);
}
sf_count_t vioRead(void* ptr, sf_count_t count, void* user) {
  const ssize_t r =
      ::read(static_cast<OutputFile*>(user)->descriptor(), ptr, static_cast<std::size_t>(count));
  return r < 0 ? 0 : r;
}
sf_count_t vioWrite(const void* ptr, sf_count_t count, void* user) {
  const long w = static_cast<OutputFile*>(user)->writeRaw(ptr, static_cast<std::size_t>(count));
  return w < 0 ? 0 : w;
}
sf_count_t vioTell(void* user) {
  return ::lseek(static_cast<OutputFile*>(user)->descriptor(), 0, SEEK_CUR);
}
}  // namespace

SignalWriter::SignalWriter(const std::string& path, double sample_rate)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path, s.fs = sample_rate;
  s.csv = signalFormatFromPath(path) == SignalFormat::kCsv;
  if (!s.csv && std::abs(sample_rate - std::round(sample_rate)) > 1e-9)
    throw InputError(path, 0, "",
                     "WAV needs an integer sample rate, got " + std::to_string(sample_rate));
  s.out = std::make_unique<OutputFile>(path, "--out");
  if (s.csv) {
    std::fprintf(s.out->stream(), "t,voltage\n");
    return;
  }
  SF_INFO info{};
  info.samplerate = static_cast<int>(std::lround(sample_rate));
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
  SF_VIRTUAL_IO io{&vioLength, &vioSeek, &vioRead, &vioWrite, &vioTell};
  s.snd = sf_open_virtual(&io, SFM_WRITE, &info, s.out.get());
  if (!s.snd) throw InputError(path, 0, "", std::string("cannot write: ") + sf_strerror(nullptr));
}

SignalWriter::~SignalWriter() {
  // Not closed: the recording is incomplete; the temporary is removed, nothing is renamed.
  if (impl_->snd) sf_close(impl_->snd);
}

void SignalWriter::write(const double* x, std::size_t n) {
  Impl& s = *impl_;
  if (!s.out || s.out->committed()) throw std::logic_error("SignalWriter::write after close");
  if (s.csv) {
    for (std::size_t i = 0; i < n; ++i, ++s.pos)
      std::fprintf(s.out->stream(), "%.9f,%.9g\n", static_cast<double>(s.pos) / s.fs, x[i]);
    if (std::ferror(s.out->stream())) s.out->commit();  // throws, naming the reason
    return;
  }
  s.buf.assign(x, x + n);
  if (sf_writef_float(s.snd, s.buf.data(), static_cast<sf_count_t>(n)) !=
      static_cast<sf_count_t>(n)) {
    sf_close(s.snd);
    s.snd = nullptr;
    s.out->recordError(EIO);  // kept only when the write itself recorded no reason
    s.out->commit();          // throws, naming the reason
  }
  s.pos += n;
}

void SignalWriter::close() {
  Impl& s = *impl_;
  if (!s.out || s.out->committed()) return;
  if (s.snd) {
    const int err = sf_close(s.snd);  // writes the final header sizes
    s.snd = nullptr;
    if (err != 0) s.out->recordError(EIO);
  }
  s.out->commit();
}

// --------------------------------------------------------------------------------------------

namespace {
void requireRange(const CsvStream& csv, const char* key, double v, double lo, double hi,
                  const char* what) {
  if (v >= lo && v <= hi) return;
  std::ostringstream m;
  m << "expected " << what << " in [" << lo << ", " << hi << "], got " << v;
  throw InputError(csv.path(), csv.line(), key, m.str());
}
void checkSpeedRow(const CsvStream& csv, const std::vector<double>& row) {
  requireRange(csv, "speed", row[1], 0.0, kMaxSpeedMps, "a speed (m/s)");
}
}  // namespace

struct SpeedTrace::Impl {
  std::unique_ptr<CsvStream> csv;
  std::vector<double> row;
  double t0, v0, t1, v1;
  double t_first = 0;
  bool end = false;
  double last_query = -1e300;
};

SpeedTrace::SpeedTrace(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.csv = std::make_unique<CsvStream>(path, std::vector<std::string>{"t", "speed"});
  if (!s.csv->next(s.row)) throw InputError(path, s.csv->line(), "", "expected rows t,speed");
  checkSpeedRow(*s.csv, s.row);
  s.t0 = s.t1 = s.t_first = s.row[0], s.v0 = s.v1 = s.row[1];
  if (s.csv->next(s.row)) {
    checkSpeedRow(*s.csv, s.row);
    s.t1 = s.row[0], s.v1 = s.row[1];
    if (!(s.t1 > s.t0)) throw InputError(path, s.csv->line(), "t", "expected increasing times");
  } else {
    s.end = true;
  }
}
SpeedTrace::~SpeedTrace() = default;

double SpeedTrace::at(double t) {
  Impl& s = *impl_;
  if (t < s.last_query) throw std::logic_error("SpeedTrace::at: time went backwards");
  s.last_query = t;
  while (!s.end && t > s.t1) {
    if (!s.csv->next(s.row)) {
      s.end = true;
      break;
    }
    if (!(s.row[0] > s.t1))
      throw InputError(s.csv->path(), s.csv->line(), "t", "expected increasing times");
    checkSpeedRow(*s.csv, s.row);
    s.t0 = s.t1, s.v0 = s.v1, s.t1 = s.row[0], s.v1 = s.row[1];
  }
  if (t < s.t_first - kSpeedHoldS || (s.end && t > s.t1 + kSpeedHoldS))
    return std::numeric_limits<double>::quiet_NaN();  // not covered by the trace
  if (t <= s.t0) return s.v0;
  if (t >= s.t1) return s.v1;
  return s.v0 + (s.v1 - s.v0) * (t - s.t0) / (s.t1 - s.t0);
}

namespace {
void checkTruthRow(const CsvStream& csv, const std::vector<double>& row) {
  requireRange(csv, "water_height_mm", row[1], 0.0, 1000.0, "a water height (mm)");
  requireRange(csv, "speed", row[2], 0.0, kMaxSpeedMps, "a speed (m/s)");
  requireRange(csv, "gear", row[3], 0.0, 20.0, "a gear");
  if (row[3] != std::round(row[3]))
    throw InputError(csv.path(), csv.line(), "gear", "expected a whole number");
}
}  // namespace

struct TruthTrace::Impl {
  std::unique_ptr<CsvStream> csv;
  std::vector<double> row;
  Row cur, next;
  bool end = false;
};

TruthTrace::TruthTrace(const std::string& path) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.csv = std::make_unique<CsvStream>(
      path, std::vector<std::string>{"t", "water_height_mm", "speed", "gear"});
  auto read = [&](Row& r) {
    if (!s.csv->next(s.row)) return false;
    checkTruthRow(*s.csv, s.row);
    r = {s.row[0], s.row[1], s.row[2], static_cast<int>(std::lround(s.row[3]))};
    return true;
  };
  if (!read(s.cur)) throw InputError(path, s.csv->line(), "", "expected truth rows");
  s.end = !read(s.next);
  // The second row is checked here like every later one in at().
  if (!s.end && !(s.next.t > s.cur.t))
    throw InputError(path, s.csv->line(), "t", "expected increasing times");
  // keep the reader for later rows
  impl_->csv = std::move(s.csv);
}
TruthTrace::~TruthTrace() = default;

bool TruthTrace::covers(double t) const { return !impl_->end || t <= impl_->cur.t + 1e-9; }

const TruthTrace::Row& TruthTrace::at(double t) {
  Impl& s = *impl_;
  while (!s.end && s.next.t <= t + 1e-9) {
    s.cur = s.next;
    if (!s.csv->next(s.row)) {
      s.end = true;
      break;
    }
    checkTruthRow(*s.csv, s.row);
    s.next = {s.row[0], s.row[1], s.row[2], static_cast<int>(std::lround(s.row[3]))};
    if (!(s.next.t > s.cur.t))
      throw InputError(s.csv->path(), s.csv->line(), "t", "expected increasing times");
  }
  return s.cur;
}

}  // namespace motomu::wetness

/// @file spectrum.cpp
/// Segment periodograms on FFTW3 (r2c, planned once per segment length) and the Welch mean.
#include "motomu/wetness/spectrum.hpp"

#include <fftw3.h>

#include <cmath>
#include <cstring>
#include <mutex>
#include <stdexcept>

namespace motomu::wetness {

namespace {
constexpr double kPi = 3.14159265358979323846;
/// FFTW's planner is not thread-safe; plans are made and destroyed under this lock.
std::mutex& plannerMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

const char* toString(WindowType w) {
  switch (w) {
    case WindowType::kHann:
      return "hann";
    case WindowType::kHamming:
      return "hamming";
    case WindowType::kRectangular:
      return "rectangular";
  }
  return "?";
}

WindowType windowFromString(const std::string& s) {
  if (s == "hann" || s == "hanning") return WindowType::kHann;
  if (s == "hamming") return WindowType::kHamming;
  if (s == "rectangular" || s == "boxcar" || s == "rect") return WindowType::kRectangular;
  throw std::invalid_argument("expected a window hann, hamming or rectangular, got '" + s + "'");
}

std::vector<double> makeWindow(WindowType type, std::size_t n) {
  std::vector<double> w(n, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double c = std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(n));
    if (type == WindowType::kHann) w[i] = 0.5 - 0.5 * c;
    if (type == WindowType::kHamming) w[i] = 0.54 - 0.46 * c;
  }
  return w;
}

std::size_t SegmentOptions::estimatedBytes() const {
  // window, buffer, work, FFT input: 4 N doubles; spectrum and FFT output: 3 (N/2+1) doubles;
  // the Welch sum and the density: 2 (N/2+1).
  return (4 * segment + 5 * (segment / 2 + 1)) * sizeof(double);
}

void SegmentOptions::validate() const {
  if (segment < 8) throw std::invalid_argument("segment: expected >= 8 samples");
  if (segment > kMaxSegment)
    throw std::invalid_argument("segment: expected at most " + std::to_string(kMaxSegment) +
                                " samples (2^24), got " + std::to_string(segment));
  if (!(overlap >= 0 && overlap < 1))
    throw std::invalid_argument("overlap: expected a fraction in [0, 1)");
  if (hop() < 1) throw std::invalid_argument("overlap: leaves no hop between segments");
}

std::size_t SegmentOptions::hop() const {
  return segment - static_cast<std::size_t>(std::llround(overlap * static_cast<double>(segment)));
}

struct SegmentSpectra::Impl {
  SegmentOptions opt;
  double fs;
  std::size_t hop;
  std::vector<double> window, buffer, work, psd;
  std::size_t filled = 0;    ///< samples in buffer
  std::size_t consumed = 0;  ///< stream index of buffer[0]
  double* in = nullptr;
  fftw_complex* out = nullptr;
  fftw_plan plan = nullptr;
  double scale;
};

SegmentSpectra::SegmentSpectra(const SegmentOptions& options, double sample_rate)
    : impl_(std::make_unique<Impl>()) {
  options.validate();
  if (!(sample_rate > 0)) throw std::invalid_argument("sample rate: expected > 0 Hz");
  Impl& s = *impl_;
  s.opt = options, s.fs = sample_rate, s.hop = options.hop();
  const std::size_t n = options.segment;
  s.window = makeWindow(options.window, n);
  s.buffer.assign(n, 0.0);
  s.psd.assign(n / 2 + 1, 0.0);
  double w2 = 0;
  for (double w : s.window) w2 += w * w;
  s.scale = 1.0 / (sample_rate * w2);
  std::lock_guard<std::mutex> lock(plannerMutex());
  s.in = fftw_alloc_real(n);
  s.out = fftw_alloc_complex(n / 2 + 1);
  s.plan = fftw_plan_dft_r2c_1d(static_cast<int>(n), s.in, s.out, FFTW_ESTIMATE);
  if (!s.plan) throw std::runtime_error("FFTW could not plan a segment FFT");
}

SegmentSpectra::~SegmentSpectra() {
  if (!impl_) return;
  std::lock_guard<std::mutex> lock(plannerMutex());
  if (impl_->plan) fftw_destroy_plan(impl_->plan);
  fftw_free(impl_->in);
  fftw_free(impl_->out);
}

std::size_t SegmentSpectra::bins() const { return impl_->psd.size(); }
double SegmentSpectra::binWidth() const {
  return impl_->fs / static_cast<double>(impl_->opt.segment);
}
double SegmentSpectra::sampleRate() const { return impl_->fs; }
const SegmentOptions& SegmentSpectra::options() const { return impl_->opt; }

void SegmentSpectra::push(const double* x, std::size_t n, const Callback& on_segment) {
  Impl& s = *impl_;
  const std::size_t len = s.opt.segment;
  std::size_t i = 0;
  while (i < n) {
    const std::size_t take = std::min(n - i, len - s.filled);
    std::memcpy(s.buffer.data() + s.filled, x + i, take * sizeof(double));
    s.filled += take, i += take;
    if (s.filled < len) break;
    // one full segment
    bool finite = true;
    double mean = 0;
    for (std::size_t k = 0; k < len; ++k) {
      if (!std::isfinite(s.buffer[k])) finite = false;
      mean += s.buffer[k];
    }
    mean /= static_cast<double>(len);
    if (s.opt.detrend == Detrend::kNone) mean = 0;
    const double* psd = nullptr;
    if (finite) {
      for (std::size_t k = 0; k < len; ++k) s.in[k] = (s.buffer[k] - mean) * s.window[k];
      fftw_execute(s.plan);
      const std::size_t nb = s.psd.size();
      for (std::size_t k = 0; k < nb; ++k) {
        const double p = (s.out[k][0] * s.out[k][0] + s.out[k][1] * s.out[k][1]) * s.scale;
        const bool single = k == 0 || (len % 2 == 0 && k == nb - 1);
        s.psd[k] = single ? p : 2 * p;
      }
      psd = s.psd.data();
    }
    on_segment(psd, s.buffer.data(), s.consumed + len);
    // keep the overlap
    std::memmove(s.buffer.data(), s.buffer.data() + s.hop, (len - s.hop) * sizeof(double));
    s.filled = len - s.hop;
    s.consumed += s.hop;
  }
}

WelchPsd::WelchPsd(const SegmentOptions& options, double sample_rate)
    : spectra_(options, sample_rate), sum_(options.segment / 2 + 1, 0.0) {}

void WelchPsd::push(const double* x, std::size_t n) {
  spectra_.push(x, n, [this](const double* psd, const double*, std::size_t) {
    if (!psd) {
      ++skipped_;
      return;
    }
    for (std::size_t k = 0; k < sum_.size(); ++k) sum_[k] += psd[k];
    ++count_;
  });
}

std::vector<double> WelchPsd::frequencies() const {
  std::vector<double> f(sum_.size());
  for (std::size_t k = 0; k < f.size(); ++k) f[k] = static_cast<double>(k) * spectra_.binWidth();
  return f;
}

std::vector<double> WelchPsd::density() const {
  if (count_ == 0)
    throw std::logic_error(
        "no complete segment with finite samples: signal shorter than one "
        "segment or all segments non-finite");
  std::vector<double> d(sum_);
  for (double& v : d) v /= static_cast<double>(count_);
  return d;
}

}  // namespace motomu::wetness

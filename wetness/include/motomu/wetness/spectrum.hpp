#pragma once
/// @file spectrum.hpp
/// Welch power spectral density (one-sided, V^2/Hz) of a streamed signal, on FFTW3.
///
/// Segment j (N samples x_j[n], window w[n], detrended) has the periodogram
///   P_j(f_k) = c_k |sum_n w[n] x_j[n] e^{-2 pi i k n / N}|^2 / (fs sum_n w[n]^2),
///   f_k = k fs / N, c_k = 1 for k = 0 and k = N/2 (N even), 2 otherwise,
/// and the estimate is the mean over segments (hop N - round(overlap N)). Then
/// sum_k P(f_k) fs/N = mean square of the windowed, detrended signal (Parseval): a white noise of
/// variance s^2 has P = 2 s^2 / fs. Same definition as scipy.signal.welch(scaling='density').

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace motomu::wetness {

enum class WindowType { kHann, kHamming, kRectangular };
const char* toString(WindowType w);
/// "hann", "hamming", "rectangular"/"boxcar"; @throws std::invalid_argument otherwise.
WindowType windowFromString(const std::string& s);
/// Periodic (DFT-even) window of length n, as scipy.signal.get_window(name, n).
std::vector<double> makeWindow(WindowType type, std::size_t n);

enum class Detrend { kNone, kConstant };

struct SegmentOptions {
  /// Largest N (2^24 samples, 336 s at 50 kHz; ~0.9 GB of buffers, estimatedBytes()).
  static constexpr std::size_t kMaxSegment = std::size_t{1} << 24;
  std::size_t segment = 512;  ///< N, samples per segment (8 .. kMaxSegment)
  double overlap = 0.5;       ///< fraction of N shared by consecutive segments, [0, 1)
  WindowType window = WindowType::kHann;
  Detrend detrend = Detrend::kConstant;  ///< subtract each segment's mean (scipy's default)
  /// @throws std::invalid_argument for segment < 8 or > kMaxSegment, or overlap outside [0, 1).
  void validate() const;
  /// The memory a SegmentSpectra / WelchPsd of these options allocates, bytes (about 52 N).
  std::size_t estimatedBytes() const;
  std::size_t hop() const;
};

/// Cuts a stream into overlapping segments and hands each one's one-sided periodogram
/// (N/2 + 1 bins, V^2/Hz) to a callback. Allocation happens in the constructor only.
class SegmentSpectra {
 public:
  /// Per segment: its periodogram (nullptr if the segment held a non-finite sample), the raw
  /// samples of the segment, and the index of the sample after the segment's last one.
  using Callback =
      std::function<void(const double* psd, const double* samples, std::size_t end_sample)>;
  SegmentSpectra(const SegmentOptions& options, double sample_rate);
  ~SegmentSpectra();
  SegmentSpectra(const SegmentSpectra&) = delete;
  SegmentSpectra& operator=(const SegmentSpectra&) = delete;

  void push(const double* x, std::size_t n, const Callback& on_segment);
  std::size_t bins() const;
  double binWidth() const;  ///< fs / N, Hz
  double sampleRate() const;
  const SegmentOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Welch estimate: the mean of the segment periodograms (segments with a non-finite sample are
/// skipped and counted).
class WelchPsd {
 public:
  WelchPsd(const SegmentOptions& options, double sample_rate);
  void push(const double* x, std::size_t n);
  std::vector<double> frequencies() const;
  /// Mean periodogram, V^2/Hz; @throws std::logic_error before the first complete segment.
  std::vector<double> density() const;
  std::size_t segments() const { return count_; }
  std::size_t skippedSegments() const { return skipped_; }

 private:
  SegmentSpectra spectra_;
  std::vector<double> sum_;
  std::size_t count_ = 0, skipped_ = 0;
};

}  // namespace motomu::wetness

#include "sfrida/guidance/audio_features.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <numbers>
#include <numeric>

#include <fftw3.h>

#include "sfrida/core/error.hpp"

namespace sfrida::planner {
namespace {

constexpr int kBins = kAudioFrame / 2 + 1;
constexpr int kMelBands = 26;
constexpr int kYinWindow = 1024;  // 64 ms: two periods of 30 Hz headroom at fmin 60 Hz
constexpr int kYinHop = 512;
constexpr double kOnsetRiseDb = 2.5;

// FFTW's planner is not thread-safe; executing a plan is.
std::mutex& fftw_mutex() {
  static std::mutex m;
  return m;
}

struct FftPlan {
  double* in{};
  fftw_complex* out{};
  fftw_plan plan{};
  FftPlan() {
    std::lock_guard lock(fftw_mutex());
    in = fftw_alloc_real(kAudioFrame);
    out = fftw_alloc_complex(kBins);
    plan = fftw_plan_dft_r2c_1d(kAudioFrame, in, out, FFTW_ESTIMATE);
  }
  ~FftPlan() {
    std::lock_guard lock(fftw_mutex());
    fftw_destroy_plan(plan);
    fftw_free(in);
    fftw_free(out);
  }
  FftPlan(const FftPlan&) = delete;
  FftPlan& operator=(const FftPlan&) = delete;
};

double to_db(double power) { return 10.0 * std::log10(power + 1e-12); }

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::clamp(q, 0.0, 1.0) * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

double hz_to_mel(double f) { return 2595.0 * std::log10(1.0 + f / 700.0); }
double mel_to_hz(double m) { return 700.0 * (std::pow(10.0, m / 2595.0) - 1.0); }

// Triangular mel filters over the FFT bins, 0..8 kHz.
std::vector<std::array<double, kBins>> mel_filters(int sample_rate) {
  std::vector<std::array<double, kBins>> filters(kMelBands);
  const double mmax = hz_to_mel(sample_rate / 2.0);
  std::array<double, kMelBands + 2> edges{};
  for (int i = 0; i < kMelBands + 2; ++i) edges[i] = mel_to_hz(mmax * i / (kMelBands + 1));
  for (int b = 0; b < kMelBands; ++b) {
    for (int k = 0; k < kBins; ++k) {
      const double f = static_cast<double>(k) * sample_rate / kAudioFrame;
      double w = 0.0;
      if (f > edges[b] && f <= edges[b + 1]) w = (f - edges[b]) / (edges[b + 1] - edges[b]);
      else if (f > edges[b + 1] && f < edges[b + 2]) w = (edges[b + 2] - f) / (edges[b + 2] - edges[b + 1]);
      filters[b][k] = w;
    }
  }
  return filters;
}

// Peaks of the onset envelope above a moving-median threshold, >= 50 ms apart.
int count_onsets(const std::vector<double>& flux, double frame_rate) {
  const int n = static_cast<int>(flux.size());
  if (n < 3) return 0;
  const int half = std::max(1, static_cast<int>(0.15 * frame_rate));
  const double global = std::accumulate(flux.begin(), flux.end(), 0.0) / n;
  const int min_gap = std::max(1, static_cast<int>(0.05 * frame_rate));
  int count = 0, last = -min_gap;
  std::vector<double> window;
  for (int i = 1; i + 1 < n; ++i) {
    if (flux[i] < flux[i - 1] || flux[i] < flux[i + 1]) continue;
    window.assign(flux.begin() + std::max(0, i - half), flux.begin() + std::min(n, i + half + 1));
    const double median = percentile(window, 0.5);
    // A peak must stand out from its neighbourhood and from the clip's mean,
    // and be a real rise of the band levels (>= kOnsetRiseDb on average).
    if (flux[i] > 1.5 * median + 0.5 * global && flux[i] >= kOnsetRiseDb && i - last >= min_gap) {
      ++count;
      last = i;
    }
  }
  return count;
}

// YIN's difference function through one FFT cross-correlation:
// d(tau) = sum x_j^2 + sum x_{j+tau}^2 - 2 sum x_j x_{j+tau}, j < w.
class YinFft {
 public:
  explicit YinFft(int n) : frame_size_(n), fft_size_(1) {
    while (fft_size_ < 2 * frame_size_) fft_size_ *= 2;
    std::lock_guard lock(fftw_mutex());
    buffer_ = fftw_alloc_real(static_cast<std::size_t>(fft_size_));
    spectrum_a_ = fftw_alloc_complex(static_cast<std::size_t>(fft_size_ / 2 + 1));
    spectrum_b_ = fftw_alloc_complex(static_cast<std::size_t>(fft_size_ / 2 + 1));
    forward_a_ = fftw_plan_dft_r2c_1d(fft_size_, buffer_, spectrum_a_, FFTW_ESTIMATE);
    forward_b_ = fftw_plan_dft_r2c_1d(fft_size_, buffer_, spectrum_b_, FFTW_ESTIMATE);
    inverse_ = fftw_plan_dft_c2r_1d(fft_size_, spectrum_a_, buffer_, FFTW_ESTIMATE);
  }
  ~YinFft() {
    std::lock_guard lock(fftw_mutex());
    fftw_destroy_plan(forward_a_);
    fftw_destroy_plan(forward_b_);
    fftw_destroy_plan(inverse_);
    fftw_free(buffer_);
    fftw_free(spectrum_a_);
    fftw_free(spectrum_b_);
  }
  YinFft(const YinFft&) = delete;
  YinFft& operator=(const YinFft&) = delete;

  double pitch(const float* x, int sample_rate, double fmin, double fmax) {
    const int tau_min = std::max(2, static_cast<int>(sample_rate / fmax));
    const int tau_max = std::min(frame_size_ / 2, static_cast<int>(sample_rate / fmin));
    if (tau_max <= tau_min + 2) return 0.0;
    const int w = frame_size_ - tau_max;
    std::fill(buffer_, buffer_ + fft_size_, 0.0);
    for (int j = 0; j < w; ++j) buffer_[j] = x[j];
    fftw_execute(forward_a_);
    for (int j = 0; j < frame_size_; ++j) buffer_[j] = x[j];
    fftw_execute(forward_b_);
    for (int k = 0; k <= fft_size_ / 2; ++k) {
      // conj(A) * B
      const double re = spectrum_a_[k][0] * spectrum_b_[k][0] + spectrum_a_[k][1] * spectrum_b_[k][1];
      const double im = spectrum_a_[k][0] * spectrum_b_[k][1] - spectrum_a_[k][1] * spectrum_b_[k][0];
      spectrum_a_[k][0] = re;
      spectrum_a_[k][1] = im;
    }
    fftw_execute(inverse_);
    std::vector<double> prefix(static_cast<std::size_t>(frame_size_) + 1, 0.0);
    for (int j = 0; j < frame_size_; ++j) prefix[j + 1] = prefix[j] + static_cast<double>(x[j]) * x[j];
    const double e0 = prefix[w];
    std::vector<double> cmnd(static_cast<std::size_t>(tau_max) + 1, 1.0);
    double running = 0.0;
    for (int tau = 1; tau <= tau_max; ++tau) {
      const double cross = buffer_[tau] / fft_size_;
      const double d = std::max(0.0, e0 + (prefix[tau + w] - prefix[tau]) - 2.0 * cross);
      running += d;
      cmnd[tau] = running > 0.0 ? d * tau / running : 1.0;
    }
    constexpr double kThreshold = 0.15;
    for (int tau = tau_min; tau < tau_max; ++tau) {
      if (cmnd[tau] < kThreshold) {
        while (tau + 1 < tau_max && cmnd[tau + 1] < cmnd[tau]) ++tau;
        // Parabolic interpolation around the dip (YIN step 5).
        const double a = cmnd[tau - 1], b = cmnd[tau], c = cmnd[tau + 1];
        const double den = a - 2.0 * b + c;
        const double shift = std::abs(den) > 1e-12 ? 0.5 * (a - c) / den : 0.0;
        return sample_rate / (tau + std::clamp(shift, -1.0, 1.0));
      }
    }
    return 0.0;
  }

 private:
  int frame_size_, fft_size_;
  double* buffer_{};
  fftw_complex *spectrum_a_{}, *spectrum_b_{};
  fftw_plan forward_a_{}, forward_b_{}, inverse_{};
};

// Attack and sustain from the frame levels (dB), floored 50 dB below the
// loudest frame so that silence before a sound does not count as an
// infinitely sharp rise.
void envelope_shape(const std::vector<double>& level_db, double max_db, AudioFeatures& f) {
  constexpr int kAttackHops = 3;  // 48 ms
  constexpr double kMaxAttackDb = 40.0;
  const double floor_db = max_db - 50.0;
  const auto at = [&](std::size_t t) { return std::max(level_db[t], floor_db); };
  double attack = 0.0;
  for (std::size_t t = 1; t < level_db.size(); ++t) {
    double before = at(t - 1);
    for (std::size_t j = 2; j <= kAttackHops && j <= t; ++j) before = std::min(before, at(t - j));
    attack = std::max(attack, at(t) - before);
  }
  f.attack_db = std::min(attack, kMaxAttackDb);
  int sounding = 0, loud = 0;
  for (double l : level_db) {
    if (l <= floor_db) continue;
    ++sounding;
    loud += l >= f.level_p95_db - 10.0;
  }
  f.sustain = sounding > 0 ? static_cast<double>(loud) / sounding : 0.0;
}

}  // namespace

double yin_pitch(const float* x, int n, int sample_rate, double fmin, double fmax) {
  YinFft yin(n);
  return yin.pitch(x, sample_rate, fmin, fmax);
}

AudioFeatures extract_audio_features(const AudioClip& clip) {
  if (clip.sample_rate != kGuidanceSampleRate)
    throw InputError(clip.source, "", "audio features need a 16 kHz clip");
  const int sr = clip.sample_rate;
  const auto& x = clip.samples;
  AudioFeatures f;
  f.duration_s = clip.duration_s();

  // Zero-pad so that even a clip shorter than one frame gets one frame.
  const int n_samples = static_cast<int>(x.size());
  const int frames = std::max(1, 1 + (n_samples - kAudioFrame + kAudioHop - 1) / kAudioHop);
  std::vector<float> padded(static_cast<std::size_t>((frames - 1) * kAudioHop + kAudioFrame), 0.0F);
  std::copy(x.begin(), x.end(), padded.begin());

  static const std::vector<std::array<double, kBins>> mel = mel_filters(kGuidanceSampleRate);
  std::array<double, kAudioFrame> hann{};
  for (int i = 0; i < kAudioFrame; ++i) hann[i] = 0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * i / kAudioFrame);

  FftPlan fft;
  std::vector<double> level_db(frames), energy(frames), centroid(frames), bandwidth(frames), flatness(frames),
      rolloff(frames), flux(frames, 0.0);
  std::vector<std::array<double, 13>> mfcc(frames);
  std::vector<double> power(kBins);
  std::vector<std::array<double, kMelBands>> melpow(frames);
  for (int t = 0; t < frames; ++t) {
    const float* frame = padded.data() + static_cast<std::size_t>(t) * kAudioHop;
    double sq = 0.0;
    for (int i = 0; i < kAudioFrame; ++i) {
      sq += static_cast<double>(frame[i]) * frame[i];
      fft.in[i] = frame[i] * hann[i];
    }
    energy[t] = sq / kAudioFrame;
    level_db[t] = to_db(energy[t]);
    fftw_execute(fft.plan);
    double total = 0.0, weighted = 0.0, log_sum = 0.0;
    for (int k = 0; k < kBins; ++k) {
      const double p = fft.out[k][0] * fft.out[k][0] + fft.out[k][1] * fft.out[k][1];
      power[k] = p;
      total += p;
      weighted += p * k * sr / kAudioFrame;
      log_sum += std::log(p + 1e-12);
    }
    const double c = total > 0.0 ? weighted / total : 0.0;
    double spread = 0.0, cum = 0.0, roll = 0.0;
    bool roll_set = false;
    for (int k = 0; k < kBins; ++k) {
      const double fk = static_cast<double>(k) * sr / kAudioFrame;
      spread += power[k] * (fk - c) * (fk - c);
      cum += power[k];
      if (!roll_set && cum >= 0.85 * total) {
        roll = fk;
        roll_set = true;
      }
    }
    centroid[t] = c;
    bandwidth[t] = total > 0.0 ? std::sqrt(spread / total) : 0.0;
    flatness[t] = total > 0.0 ? std::exp(log_sum / kBins) / (total / kBins + 1e-12) : 0.0;
    rolloff[t] = roll;
    std::array<double, kMelBands> logmel{};
    for (int b = 0; b < kMelBands; ++b) {
      double e = 0.0;
      for (int k = 0; k < kBins; ++k) e += mel[b][k] * power[k];
      melpow[t][b] = e;
      logmel[b] = std::log(e + 1e-10);
    }
    for (int q = 0; q < 13; ++q) {
      double s = 0.0;
      for (int b = 0; b < kMelBands; ++b) s += logmel[b] * std::cos(std::numbers::pi * q * (b + 0.5) / kMelBands);
      mfcc[t][q] = s;
    }
  }

  // Frames within 50 dB of the loudest count as sound; the rest as silence.
  const double max_db = *std::max_element(level_db.begin(), level_db.end());
  std::vector<int> active;
  for (int t = 0; t < frames; ++t)
    if (level_db[t] > max_db - 50.0) active.push_back(t);

  double mean_sq = 0.0;
  for (float s : x) mean_sq += static_cast<double>(s) * s;
  f.loudness_db = to_db(mean_sq / std::max<std::size_t>(1, x.size()));
  f.rms_envelope.resize(frames);
  for (int t = 0; t < frames; ++t) f.rms_envelope[t] = std::sqrt(energy[t]);
  f.level_p10_db = percentile(level_db, 0.10);
  f.level_p95_db = percentile(level_db, 0.95);
  double fluct = 0.0;
  for (int t = 1; t < frames; ++t) fluct += std::min(20.0, std::abs(level_db[t] - level_db[t - 1]));
  f.fluctuation_db = frames > 1 ? fluct / (frames - 1) : 0.0;
  envelope_shape(level_db, max_db, f);

  double wsum = 0.0;
  for (int t : active) {
    const double w = energy[t];
    wsum += w;
    f.centroid_hz += w * centroid[t];
    f.bandwidth_hz += w * bandwidth[t];
    f.flatness += w * flatness[t];
    f.rolloff_hz += w * rolloff[t];
  }
  if (wsum > 0.0) {
    f.centroid_hz /= wsum;
    f.bandwidth_hz /= wsum;
    f.flatness /= wsum;
    f.rolloff_hz /= wsum;
  }
  for (int t : active)
    for (int q = 0; q < 13; ++q) f.mfcc[q] += mfcc[t][q] / static_cast<double>(active.size());

  // Onset envelope: mean positive rise of the mel band levels [dB] between
  // hops, bands floored 60 dB below the loudest band so silence stays quiet.
  {
    double peak_band = 1e-20;
    for (const auto& m : melpow)
      for (double e : m) peak_band = std::max(peak_band, e);
    const double floor = peak_band * 1e-6;
    for (int t = 1; t < frames; ++t) {
      double rise = 0.0;
      for (int b = 0; b < kMelBands; ++b)
      {
        // Against the larger of the two previous hops (as SuperFlux's max
        // filter does) so that noise flicker does not read as onsets.
        const double before = std::max(melpow[t - 1][b], t >= 2 ? melpow[t - 2][b] : 0.0);
        rise += std::max(0.0, 10.0 * std::log10((melpow[t][b] + floor) / (before + floor)));
      }
      flux[t] = rise / kMelBands;
    }
  }
  const double frame_rate = static_cast<double>(sr) / kAudioHop;
  f.onset_rate = count_onsets(flux, frame_rate) / std::max(f.duration_s, 1e-3);

  // Tempo: autocorrelation of the mean-removed onset envelope over 40..240 BPM.
  {
    const double mean = std::accumulate(flux.begin(), flux.end(), 0.0) / frames;
    std::vector<double> e(frames);
    for (int t = 0; t < frames; ++t) e[t] = flux[t] - mean;
    double r0 = 0.0;
    for (double v : e) r0 += v * v;
    const int lag_min = static_cast<int>(frame_rate * 60.0 / 240.0);
    const int lag_max = std::min(frames - 1, static_cast<int>(frame_rate * 60.0 / 40.0));
    double best = 0.0;
    int best_lag = 0;
    for (int lag = lag_min; lag <= lag_max; ++lag) {
      double r = 0.0;
      for (int t = 0; t + lag < frames; ++t) r += e[t] * e[t + lag];
      if (r > best) {
        best = r;
        best_lag = lag;
      }
    }
    f.tempo_bpm = best_lag > 0 ? 60.0 * frame_rate / best_lag : 0.0;
    f.tempo_strength = r0 > 0.0 ? std::clamp(best / r0, 0.0, 1.0) : 0.0;
  }

  // Pitch: YIN on 64 ms windows every 32 ms, over frames with sound.
  {
    std::vector<double> f0;
    YinFft yin(kYinWindow);
    int sounding = 0;
    const double gate = std::pow(10.0, (max_db - 40.0) / 10.0);
    for (std::size_t start = 0; start + kYinWindow <= x.size(); start += kYinHop) {
      double sq = 0.0;
      for (int i = 0; i < kYinWindow; ++i) sq += static_cast<double>(x[start + i]) * x[start + i];
      if (sq / kYinWindow < gate) continue;
      ++sounding;
      const double p = yin.pitch(x.data() + start, sr, 60.0, 1000.0);
      if (p > 0.0) f0.push_back(p);
    }
    f.voiced_fraction = sounding > 0 ? static_cast<double>(f0.size()) / sounding : 0.0;
    if (!f0.empty()) {
      f.pitch_hz = percentile(f0, 0.5);
      f.pitch_range_st = 12.0 * std::log2(percentile(f0, 0.9) / percentile(f0, 0.1));
    }
  }
  return f;
}

}  // namespace sfrida::planner

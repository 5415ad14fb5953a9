#pragma once
/// Audio descriptors of a 16 kHz clip (FFTW): loudness and its envelope,
/// spectral shape, onsets and tempo, pitch (YIN) and MFCCs.
#include <array>
#include <vector>

#include "sfrida/guidance/audio_clip.hpp"

namespace sfrida::planner {

/// Frame and hop of the spectral analysis at 16 kHz (32 ms / 16 ms).
inline constexpr int kAudioFrame = 512;
inline constexpr int kAudioHop = 256;

struct AudioFeatures {
  double duration_s{};
  std::vector<double> rms_envelope{};  ///< frame RMS, one per hop (16 ms)
  double loudness_db{};       ///< overall RMS level [dBFS]
  double level_p10_db{};      ///< 10th percentile of frame level [dBFS]
  double level_p95_db{};      ///< 95th percentile of frame level [dBFS]
  double fluctuation_db{};    ///< mean |change| of frame level between hops [dB] (roughness proxy)
  double centroid_hz{};       ///< energy-weighted mean spectral centroid [Hz]
  double bandwidth_hz{};      ///< energy-weighted spectral spread [Hz]
  double flatness{};          ///< energy-weighted spectral flatness, 0 (tonal) .. 1 (white noise)
  double rolloff_hz{};        ///< frequency below which 85 % of the energy lies [Hz]
  double onset_rate{};        ///< detected onsets per second [1/s]
  double tempo_bpm{};         ///< strongest periodicity of the onset envelope, 40..240 [BPM]
  double tempo_strength{};    ///< its normalised autocorrelation, 0..1
  double pitch_hz{};          ///< median YIN f0 of voiced frames [Hz], 0 when none
  double pitch_range_st{};    ///< 10th..90th percentile f0 range [semitones]
  double voiced_fraction{};   ///< share of non-silent frames with a pitch, 0..1
  double attack_db{};         ///< sharpest rise of the frame level within 48 ms [dB], 0..40 (percussive attack)
  double sustain{};           ///< share of sounding frames within 10 dB of the 95th percentile level, 0..1
  std::array<double, 13> mfcc{};  ///< mean MFCCs of non-silent frames (26 mel bands, DCT-II)
};

/// Extracts the features of a 16 kHz clip (throws InputError for another rate).
AudioFeatures extract_audio_features(const AudioClip& clip);

/// YIN fundamental-frequency estimate of one window (de Cheveigne & Kawahara
/// 2002, threshold 0.15) in [fmin, fmax] Hz; 0 when unvoiced.
double yin_pitch(const float* x, int n, int sample_rate, double fmin = 60.0, double fmax = 1000.0);

}  // namespace sfrida::planner

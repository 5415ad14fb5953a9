// Audio input, features, the cross-modal sound encoder and the prosody model
// on the generated sample sounds (scripts/make_assets.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <fstream>
#include <numbers>

#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/guidance/audio_features.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/guidance/speech_prosody.hpp"

namespace sfrida::planner {
namespace {

std::filesystem::path asset(const std::string& rel) { return std::filesystem::path(SFRIDA_SOURCE_DIR) / "assets" / rel; }

std::vector<double> encode(const std::string& rel) { return CrossModalAudioEncoder().encode(read_audio(asset(rel))); }

int axis(std::string_view name) {
  const auto names = shared_axis_names();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

void print(const std::string& what, const std::vector<double>& v) {
  std::printf("%-14s", what.c_str());
  for (std::size_t i = 0; i < v.size(); ++i) std::printf(" %s %+.2f", std::string(shared_axis_names()[i]).c_str(), v[i]);
  std::printf("\n");
}

TEST(AudioClip, ReadsWavFlacOggAsMono16k) {
  for (const char* f : {"sounds/rain.wav", "sounds/rain.flac", "sounds/bell.ogg", "speech/sad.wav"}) {
    const AudioClip c = read_audio(asset(f));
    EXPECT_EQ(c.sample_rate, 16000) << f;
    EXPECT_GT(c.duration_s(), 1.0) << f;
  }
}

TEST(AudioClip, ResamplesOtherRates) {
  std::vector<float> tone(44100);
  for (std::size_t i = 0; i < tone.size(); ++i) tone[i] = 0.5F * std::sin(2.0 * std::numbers::pi * 440.0 * i / 44100.0);
  const AudioClip c = make_clip(tone, 44100, "tone");
  EXPECT_NEAR(c.duration_s(), 1.0, 1e-3);
  EXPECT_NEAR(extract_audio_features(c).pitch_hz, 440.0, 2.0);
}

TEST(AudioClip, BadFilesAreInputErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "sfrida_guidance_audio_test";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "corrupt.wav") << "RIFF this is not a wave file";
  std::ofstream(dir / "empty.wav");
  EXPECT_THROW(read_audio(dir / "missing.wav"), InputError);
  EXPECT_THROW(read_audio(dir / "corrupt.wav"), InputError);
  EXPECT_THROW(read_audio(dir / "empty.wav"), InputError);
  EXPECT_THROW(make_clip(std::vector<float>(16000, 0.0F), 16000, "silence"), InputError);
  EXPECT_THROW(make_clip({}, 16000, "nothing"), InputError);
  // The silence refusal names the clip and says why.
  std::string message;
  try {
    (void)make_clip(std::vector<float>(16000, 0.0F), 16000, "quiet.wav");
  } catch (const InputError& e) {
    message = e.what();
  }
  EXPECT_NE(message.find("quiet.wav"), std::string::npos) << message;
  EXPECT_NE(message.find("silent"), std::string::npos) << message;
}

/// A 16-bit mono WAV of a 440 Hz tone; `claimed_bytes` is what its header
/// says the data chunk holds (the file holds `frames` samples whatever it says).
std::string wav_bytes(std::uint32_t rate, std::uint32_t frames, std::uint32_t claimed_bytes) {
  std::string b;
  auto u32 = [&](std::uint32_t v) { for (int i = 0; i < 4; ++i) b += static_cast<char>(v >> (8 * i)); };
  auto u16 = [&](std::uint16_t v) { b += static_cast<char>(v); b += static_cast<char>(v >> 8); };
  b += "RIFF";
  u32(36 + claimed_bytes);
  b += "WAVEfmt ";
  u32(16);
  u16(1);  // PCM
  u16(1);  // mono
  u32(rate);
  u32(rate * 2);
  u16(2);
  u16(16);
  b += "data";
  u32(claimed_bytes);
  for (std::uint32_t i = 0; i < frames; ++i) u16(static_cast<std::uint16_t>(static_cast<std::int16_t>(8000 * std::sin(2.0 * std::numbers::pi * 440.0 * i / rate))));
  return b;
}

TEST(AudioClip, RefusesRatesAndLengthsOutsideTheCapsWithoutTrustingTheHeader) {
  const auto dir = std::filesystem::temp_directory_path() / "sfrida_guidance_audio_caps_test";
  std::filesystem::create_directories(dir);
  const auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    return dir / name;
  };
  const auto message = [](const std::filesystem::path& f) -> std::string {
    try {
      (void)read_audio(f);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  // 1 Hz would resample 1000 samples into 16 million.
  const auto slow = write("one_hz.wav", wav_bytes(1, 1000, 2000));
  EXPECT_NE(message(slow).find("sample rate 1 Hz: must be in [1000, 768000] Hz"), std::string::npos) << message(slow);
  // A header that claims 2 GB of data over 0.5 s of samples: what the file holds is read.
  const AudioClip c = read_audio(write("lying.wav", wav_bytes(16000, 8000, 0x7FFFFF00U)));
  EXPECT_NEAR(c.duration_s(), 0.5, 1e-3);
  EXPECT_THROW(make_clip(std::vector<float>(16000, 0.5F), 999, "slow"), InputError);
}

TEST(AudioFeatures, MeasureWhatTheSoundsWereMadeOf) {
  const auto bell = extract_audio_features(read_audio(asset("sounds/bell.wav")));
  const auto drone = extract_audio_features(read_audio(asset("sounds/drone.wav")));
  const auto rain = extract_audio_features(read_audio(asset("sounds/rain.wav")));
  const auto fire = extract_audio_features(read_audio(asset("sounds/survey_fire.wav")));
  // The bell's partials 1760, 2640, 4400 Hz share the fundamental 880 Hz.
  EXPECT_NEAR(bell.pitch_hz, 880.0, 15.0);
  EXPECT_GT(bell.centroid_hz, 5.0 * drone.centroid_hz);
  EXPECT_GT(rain.flatness, 50.0 * bell.flatness);  // noise vs partials
  EXPECT_LT(drone.onset_rate, 0.5);                // a steady tone
  EXPECT_GT(fire.onset_rate, 4.0);                 // crackles
  EXPECT_GT(bell.rolloff_hz, drone.rolloff_hz);
  EXPECT_GT(bell.bandwidth_hz, 0.0);
  // Attack and sustain (measured: explosion 40 dB, drill 1.3 dB; drill
  // sustain 1.00, the ocean's swells 0.65).
  const auto explosion = extract_audio_features(read_audio(asset("sounds/survey_explosion.wav")));
  const auto drill = extract_audio_features(read_audio(asset("sounds/survey_drill.wav")));
  const auto ocean = extract_audio_features(read_audio(asset("sounds/ocean.wav")));
  EXPECT_GT(explosion.attack_db, 30.0);
  EXPECT_LT(drill.attack_db, 6.0);
  EXPECT_LE(explosion.attack_db, 40.0);
  EXPECT_GT(drill.sustain, 0.95);
  EXPECT_LT(ocean.sustain, drill.sustain - 0.2);
  for (double m : bell.mfcc) EXPECT_TRUE(std::isfinite(m));
  EXPECT_EQ(bell.rms_envelope.size(), static_cast<std::size_t>(1 + (read_audio(asset("sounds/bell.wav")).samples.size() - kAudioFrame + kAudioHop - 1) / kAudioHop));
}

TEST(SoundEncoder, ContrastingSoundsPointOppositeWays) {
  const auto thunder = encode("sounds/thunder.wav"), bird = encode("sounds/birdsong.wav");
  const auto drone = encode("sounds/drone.wav"), bell = encode("sounds/bell.wav");
  print("thunder", thunder);
  print("birdsong", bird);
  print("drone", drone);
  print("bell", bell);
  // Thunder: darker, less saturated, larger shapes, bluer than birdsong.
  EXPECT_LT(thunder[axis("lightness")], bird[axis("lightness")] - 1.0);
  EXPECT_LT(thunder[axis("saturation")], bird[axis("saturation")] - 0.5);
  EXPECT_GT(thunder[axis("size")], bird[axis("size")] + 0.5);
  EXPECT_LT(thunder[axis("yellowness")], bird[axis("yellowness")]);
  // The drone: darker and larger than the bell.
  EXPECT_LT(drone[axis("lightness")], bell[axis("lightness")] - 1.0);
  EXPECT_GT(drone[axis("size")], bell[axis("size")] + 0.5);
  EXPECT_LT(cosine_similarity(thunder, bird), 0.3);
  EXPECT_LT(cosine_similarity(drone, bell), 0.3);
}

TEST(SoundEncoder, SurveySoundsAreDistinct) {
  const char* names[] = {"drill", "explosion", "fire", "raining", "thunder", "thunderstorm"};
  std::vector<std::vector<double>> v;
  for (const char* n : names) v.push_back(encode(std::string("sounds/survey_") + n + ".wav"));
  std::printf("audio-audio cosine of the six survey sounds:\n");
  double off_diagonal = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    std::printf("%-13s", names[i]);
    for (std::size_t j = 0; j < v.size(); ++j) {
      std::printf(" %+.2f", cosine_similarity(v[i], v[j]));
      if (i != j) {
        // Measured: at most 0.92 (explosion and thunder, two rumbles); the
        // others at most 0.76 (fire and thunderstorm).
        EXPECT_LT(cosine_similarity(v[i], v[j]), 0.95) << names[i] << " vs " << names[j];
        off_diagonal += cosine_similarity(v[i], v[j]);
      }
    }
    std::printf("\n");
  }
  // The mean over the 30 ordered pairs, measured 0.074: the sounds spread over the space.
  off_diagonal /= static_cast<double>(v.size() * (v.size() - 1));
  std::printf("mean off-diagonal cosine %.3f\n", off_diagonal);
  EXPECT_LT(off_diagonal, 0.25);
}

TEST(Prosody, ExcitedAndSadReadingsOfOneSentence) {
  const ProsodyEmotionModel model;
  const auto fe = extract_audio_features(read_audio(asset("speech/excited.wav")));
  const auto fs = extract_audio_features(read_audio(asset("speech/sad.wav")));
  const Pad pe = prosody_pad(measure_prosody(fe)), ps = prosody_pad(measure_prosody(fs));
  const auto ee = model.predict(read_audio(asset("speech/excited.wav")));
  const auto es = model.predict(read_audio(asset("speech/sad.wav")));
  std::printf("excited: f0 %.0f Hz range %.1f st level %.1f dB rate %.1f/s -> P %+.2f A %+.2f D %+.2f top %s\n",
              fe.pitch_hz, fe.pitch_range_st, fe.level_p95_db, fe.onset_rate, pe.pleasure, pe.arousal, pe.dominance,
              std::string(emotion_names()[top_emotion(ee)]).c_str());
  std::printf("sad:     f0 %.0f Hz range %.1f st level %.1f dB rate %.1f/s -> P %+.2f A %+.2f D %+.2f top %s\n",
              fs.pitch_hz, fs.pitch_range_st, fs.level_p95_db, fs.onset_rate, ps.pleasure, ps.arousal, ps.dominance,
              std::string(emotion_names()[top_emotion(es)]).c_str());
  EXPECT_GT(pe.arousal, ps.arousal + 0.3);
  EXPECT_NE(top_emotion(ee), top_emotion(es));
  EXPECT_EQ(top_emotion(es), 7);  // sadness
}

}  // namespace
}  // namespace sfrida::planner

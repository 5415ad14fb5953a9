// Speech tone on held-out voices (docs/guidance.md#speech-tone-on-held-out-voices):
//
//   scripts/make_speech_tone_set.sh build/tone_set
//   build/tests/bench/speech_tone_survey build/tone_set
//
// Reads every recording of the manifest, measures its prosody and the
// built-in model's pleasure and arousal (ProsodyEmotionModel's PAD), prints
// the mean per tone and split, and on each split the share of ordered pairs:
// arousal excited > angry > calm > sad (6 pairs per voice and sentence, and
// over every pair of readings of two tones across voices) and
// pleasure excited > calm > sad, calm > angry, excited > angry (5 pairs).
// A reported figure, not a test.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/guidance/speech_prosody.hpp"

namespace {

using namespace sfrida::planner;

const std::vector<std::string> kTones = {"excited", "angry", "calm", "sad"};

struct Reading {
  std::string file, tone, split, voice, sentence;
  Prosody prosody;
  Pad pad;
};

int tone_index(const std::string& t) {
  return static_cast<int>(std::find(kTones.begin(), kTones.end(), t) - kTones.begin());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: speech_tone_survey SET_DIR\n");
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  std::ifstream in(dir / "manifest.tsv");
  if (!in) {
    std::fprintf(stderr, "speech_tone_survey: cannot read %s\n", (dir / "manifest.tsv").c_str());
    return 2;
  }
  std::vector<Reading> all;
  std::string line;
  try {
    while (std::getline(in, line)) {
      std::istringstream f(line);
      Reading r;
      std::getline(f, r.file, '\t');
      std::getline(f, r.tone, '\t');
      std::getline(f, r.split, '\t');
      std::getline(f, r.voice, '\t');
      if (tone_index(r.tone) == static_cast<int>(kTones.size())) throw std::runtime_error("unknown tone " + r.tone);
      r.sentence = r.file.substr(r.file.rfind('_'));
      r.prosody = measure_prosody(extract_audio_features(read_audio(dir / r.file)));
      r.pad = prosody_pad(r.prosody);
      all.push_back(r);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "speech_tone_survey: %s\n", e.what());
    return 2;
  }
  for (const std::string split : {"design", "heldout"}) {
    std::printf("%s split: mean per tone\n%-8s %8s %8s %8s %8s %8s %8s %8s\n", split.c_str(), "tone", "f0 Hz",
                "range st", "p95 dB", "rate /s", "P", "A", "D");
    for (const auto& t : kTones) {
      double n = 0, f0 = 0, rg = 0, en = 0, rt = 0, p = 0, a = 0, d = 0;
      for (const auto& r : all)
        if (r.split == split && r.tone == t) {
          ++n;
          f0 += r.prosody.pitch_hz;
          rg += r.prosody.pitch_range_st;
          en += r.prosody.energy_db;
          rt += r.prosody.rate;
          p += r.pad.pleasure;
          a += r.pad.arousal;
          d += r.pad.dominance;
        }
      if (n == 0) continue;
      std::printf("%-8s %8.1f %8.2f %8.1f %8.2f %+8.2f %+8.2f %+8.2f\n", t.c_str(), f0 / n, rg / n, en / n, rt / n, p / n,
                  a / n, d / n);
    }
    // Group by voice and sentence: one reading per tone.
    std::map<std::string, std::map<int, const Reading*>> groups;
    for (const auto& r : all)
      if (r.split == split) groups[r.voice + r.sentence][tone_index(r.tone)] = &r;
    int a_ok = 0, a_all = 0, p_ok = 0, p_all = 0;
    const std::vector<std::pair<int, int>> pleasure_pairs = {{0, 2}, {2, 3}, {0, 3}, {2, 1}, {0, 1}};
    for (const auto& [key, g] : groups) {
      if (g.size() != kTones.size()) continue;
      for (int i = 0; i < 4; ++i)
        for (int j = i + 1; j < 4; ++j, ++a_all) a_ok += g.at(i)->pad.arousal > g.at(j)->pad.arousal;
      for (const auto& [hi, lo] : pleasure_pairs) {
        ++p_all;
        p_ok += g.at(hi)->pad.pleasure > g.at(lo)->pad.pleasure;
      }
    }
    // Across voices: every pair of readings of two tones, whatever their voices.
    int x_ok = 0, x_all = 0;
    for (const auto& r : all)
      for (const auto& q : all)
        if (r.split == split && q.split == split && tone_index(r.tone) < tone_index(q.tone)) {
          ++x_all;
          x_ok += r.pad.arousal > q.pad.arousal;
        }
    std::printf("  arousal excited > angry > calm > sad across voices: %d/%d pairs (%.1f %%)\n", x_ok, x_all,
                100.0 * x_ok / std::max(x_all, 1));
    std::printf("  arousal excited > angry > calm > sad: %d/%d pairs (%.1f %%)\n", a_ok, a_all,
                100.0 * a_ok / std::max(a_all, 1));
    std::printf("  pleasure excited > calm > sad, calm > angry, excited > angry: %d/%d pairs (%.1f %%)\n\n", p_ok,
                p_all, 100.0 * p_ok / std::max(p_all, 1));
  }
  return 0;
}

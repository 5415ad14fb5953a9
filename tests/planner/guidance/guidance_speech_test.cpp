// Transcription of espeak-ng prompts with PocketSphinx: word error rate in
// the grammar mode (asserted) and the open language model (reported), and
// the external --transcriber path.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/guidance/text_lexicon.hpp"
#include "sfrida/guidance/transcriber.hpp"

namespace sfrida::planner {
namespace {

std::filesystem::path speech(const std::string& f) {
  return std::filesystem::path(SFRIDA_SOURCE_DIR) / "assets" / "speech" / f;
}

std::vector<std::pair<std::string, std::string>> prompts() {
  std::ifstream in(speech("prompts.txt"));
  std::vector<std::pair<std::string, std::string>> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto tab = line.find('\t');
    if (tab != std::string::npos) out.emplace_back(line.substr(0, tab), line.substr(tab + 1));
  }
  return out;
}

// `voice_suffix` "" for the female en-us+f2 readings, "_m" for the male ones.
// `hypothesis_words`, when given, receives the number of words transcribed.
double corpus_wer(const Transcriber& t, const char* label, const std::string& voice_suffix = "", std::size_t max = 6,
                  std::size_t* hypothesis_words = nullptr) {
  double errors = 0.0, words = 0.0;
  if (hypothesis_words) *hypothesis_words = 0;
  std::size_t count = 0;
  for (auto [file, ref] : prompts()) {
    if (count++ >= max) break;
    file.insert(file.size() - 4, voice_suffix);
    const auto clip = read_audio(speech(file));
    const std::string hyp = t.transcribe(clip, speech(file));
    const double n = static_cast<double>(tokenize_words(ref).size());
    errors += word_error_rate(ref, hyp) * n;
    words += n;
    if (hypothesis_words) *hypothesis_words += tokenize_words(hyp).size();
    std::printf("[%s] %-12s ref: %-36s hyp: %s\n", label, file.c_str(), ref.c_str(), hyp.c_str());
  }
  return words > 0 ? errors / words : 1.0;
}

TEST(WordErrorRate, Levenshtein) {
  EXPECT_DOUBLE_EQ(word_error_rate("a blue sea", "a blue sea"), 0.0);
  EXPECT_DOUBLE_EQ(word_error_rate("a blue sea", "a sea"), 1.0 / 3.0);
  EXPECT_DOUBLE_EQ(word_error_rate("a blue sea", "the blue sea and"), 2.0 / 3.0);
}

TEST(Transcription, GrammarModeOnPaintingPrompts) {
  ASSERT_EQ(prompts().size(), 6u);
  const PocketSphinxTranscriber grammar(AsrMode::grammar);
  const double wer = corpus_wer(grammar, "grammar");
  std::printf("PocketSphinx grammar-mode WER over %zu prompts (voice en-us+f2): %.1f %%\n", prompts().size(),
              100.0 * wer);
  EXPECT_LE(wer, 0.30);
  const double wer_m = corpus_wer(grammar, "grammar, male", "_m");
  std::printf("PocketSphinx grammar-mode WER, default male voice: %.1f %%\n", 100.0 * wer_m);
  EXPECT_LE(wer_m, 0.5);  // measured 34.4 %
}

TEST(Transcription, OpenLanguageModelIsReported) {
  const PocketSphinxTranscriber open(AsrMode::open);
  std::size_t words = 0;
  const double wer = corpus_wer(open, "open", "", 3, &words);
  std::printf("PocketSphinx open-LM WER over 3 prompts: %.1f %% (%zu words heard)\n", 100.0 * wer, words);
  // Measured 105.3 %: more words than were said (insertions), so the WER
  // alone cannot tell it from an empty transcript (100 %); the words can.
  EXPECT_LE(wer, 1.3);
  EXPECT_GE(words, 10u);  // measured 18 (19 were said)
}

TEST(Transcription, ExternalCommand) {
  const auto dir = std::filesystem::temp_directory_path() / "sfrida_guidance_speech_test";
  std::filesystem::create_directories(dir);
  const auto script = dir / "fake_asr.sh";
  std::ofstream(script) << "#!/bin/sh\necho \"Paint  a RED sky\" # $1\n";
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  const auto clip = read_audio(speech("prompt1.wav"));
  EXPECT_EQ(CommandTranscriber(script.string()).transcribe(clip, speech("prompt1.wav")), "paint a red sky");
  EXPECT_THROW(CommandTranscriber("false").transcribe(clip, speech("prompt1.wav")), InputError);
}

}  // namespace
}  // namespace sfrida::planner

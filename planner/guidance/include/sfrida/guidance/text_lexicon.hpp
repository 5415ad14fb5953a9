#pragma once
/// Text guidance from a built-in lexicon: colour words, objects with their
/// typical colours and places on the canvas, and mood words with emotions.
/// A prompt such as "paint a blue sea under a red sky" becomes colour goals
/// per region (blue at the bottom, red at the top) and an emotion.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "sfrida/core/color.hpp"
#include "sfrida/guidance/emotion_model.hpp"

namespace sfrida {

/// Where on the canvas an object usually is.
enum class Region { anywhere, top, bottom };

/// One word the lexicon knows.
struct LexiconEntry {
  std::string_view word;
  enum class Kind { colour, object, mood, filler } kind;
  Rgb colour{};          ///< colour words and objects' typical colour
  Region region{Region::anywhere};
  int emotion{-1};       ///< mood words (and a few objects): ArtEmis index, else -1
};

/// Every entry.
std::span<const LexiconEntry> lexicon();
/// The entry for a word (lower-case; plural "s" tolerated), if any.
const LexiconEntry* lookup_word(std::string_view word);

/// A colour the text asks for, where.
struct ColourGoal {
  Rgb colour{};
  Region region{Region::anywhere};
  std::string words;  ///< e.g. "red sky"
  bool operator==(const ColourGoal&) const = default;
};

/// What a prompt means to the planner.
struct TextMeaning {
  std::vector<ColourGoal> colours;
  EmotionVector emotion{};  ///< sum of mood words' emotions (zero when none)
  bool has_emotion{false};
  std::vector<std::string> unknown_words;  ///< words the lexicon does not know
};

/// Parses a prompt: a colour word modifies the next object word ("red sky");
/// an object without a colour word brings its typical colour; a lone colour
/// word is a goal anywhere.
TextMeaning interpret_text(std::string_view text);

/// Lower-case words of a text (letters only).
std::vector<std::string> tokenize_words(std::string_view text);

}  // namespace sfrida

#pragma once
/// The guidance options shared by `sfrida plan` and `sfrida paint`
/// (--audio, --speech, --emotion, --text, --sketch, --style, --init and weights).
#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "sfrida/core/canvas.hpp"
#include "sfrida/core/image.hpp"
#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/objective/objective.hpp"

namespace sfrida::app {

struct GuidanceCli;  // option values, defined in guidance_options.cpp

/// Adds the guidance options to `cmd`; the returned object keeps their values.
std::shared_ptr<GuidanceCli> add_guidance_options(CLI::App* cmd);

/// True when at least one guidance input was given.
bool has_guidance(const GuidanceCli& cli);

/// What the guidance inputs were, as read: for the run report (report.html
/// shows the sounds, the transcript and the emotion).
struct GuidanceRecord {
  std::optional<planner::AudioClip> audio, speech;  ///< the clips as the encoders heard them
  std::string transcript, speech_tone;              ///< of --speech
  std::string emotion, text, sketch, style, init;   ///< as given
  int init_markers{0};     ///< canvas markers --init was registered with (0: a plain picture, resized)
  double init_rms_m{0.0};  ///< the registration's RMS residual [m]
};

/// Adds a weighted term for every guidance input given (reads and checks the
/// files; throws InputError naming a bad one, or the option, with `who` = the
/// command, e.g. "sfrida plan"); returns what was read.
GuidanceRecord add_guidance_terms(const GuidanceCli& cli, const CanvasRaster& raster, std::uint64_t seed,
                                  planner::Objective& objective, const std::string& who);

/// The --init image at the raster size, or a white canvas when not given.
/// A photo that shows the canvas markers is registered (and white-balanced)
/// instead of resized; `record` says which it was. Throws InputError naming
/// the file when it shows some markers but too few to register.
Image initial_canvas(const GuidanceCli& cli, const CanvasRaster& raster, GuidanceRecord& record);

}  // namespace sfrida::app

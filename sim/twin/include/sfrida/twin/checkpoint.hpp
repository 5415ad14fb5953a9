#pragma once
/// The checkpoint file of a twin run (docs/twin.md#checkpoints): what resuming
/// needs and nothing more, compressed, with a digest that catches truncation
/// and corruption. Twin::save_checkpoint and Twin::load_checkpoint build and
/// restore the state; this is the envelope around it.
///
/// Layout (little-endian): "SFCP" u32, version u32, extra size u64, extra
/// (the caller's text: the run's fingerprint and where to go on), scene
/// digest u64, state size u64, compressed size u64, zlib stream of the
/// state, digest u64 of every byte before it.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

namespace sfrida::sim {

inline constexpr std::uint32_t kCheckpointMagic = 0x53464350;  // "SFCP"
inline constexpr std::uint32_t kCheckpointVersion = 5;  // 3: the integration state only, compressed; 4: + effort clamp figures; 5: fixed-point dry paint

struct CheckpointFile {
  std::string extra;              ///< the caller's text
  std::uint64_t scene_digest{};   ///< content_hash of the scene's MJCF
  std::string state;              ///< the twin's state, uncompressed
};

/// The file's bytes.
std::string encode_checkpoint(const CheckpointFile& checkpoint);

/// Parses a checkpoint's bytes. Refuses a state larger than `max_state`
/// bytes before allocating it. Throws InputError naming `file` (and what is
/// wrong) for anything that is not an intact checkpoint of this version.
CheckpointFile decode_checkpoint(std::string_view bytes, const std::string& file, std::size_t max_state);

}  // namespace sfrida::sim

// The checkpoint envelope, and the twin's state in it: Twin::save_checkpoint
// and Twin::load_checkpoint live here, apart from the simulation loop
// (docs/twin.md#checkpoints).
#include "sfrida/twin/checkpoint.hpp"

#include <mujoco/mujoco.h>
#include <zlib.h>

#include <cstring>
#include <istream>
#include <ostream>
#include <stdexcept>
#include <streambuf>
#include <type_traits>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/content_hash.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/twin/twin.hpp"

namespace sfrida::sim {
namespace {

// The most stroke records a checkpoint may hold (a plan has at most 5000 strokes).
constexpr std::size_t kMaxStrokeRecords = 100000;
// One stroke record in the file: an int32 and eight 8-byte fields.
constexpr std::size_t kRecordBytes = 4 + 8 * 8;

template <class T>
void put(std::string& out, const T& v) {
  static_assert(std::is_trivially_copyable_v<T>);
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

/// Reads fixed-size values from a byte range; throws RuntimeFailure past its end.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    std::memcpy(&v, take(sizeof v).data(), sizeof v);
    return v;
  }
  std::string_view take(std::size_t n) {
    if (n > bytes_.size() - at_) throw RuntimeFailure("truncated");
    const std::string_view s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::size_t offset() const { return at_; }
  std::size_t left() const { return bytes_.size() - at_; }

 private:
  std::string_view bytes_;
  std::size_t at_{0};
};

/// An output stream buffer that appends to a string (no intermediate copy).
class AppendBuffer : public std::streambuf {
 public:
  explicit AppendBuffer(std::string& out) : out_(out) {}

 protected:
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    out_.append(s, static_cast<std::size_t>(n));
    return n;
  }
  int_type overflow(int_type c) override {
    if (!traits_type::eq_int_type(c, traits_type::eof())) out_.push_back(traits_type::to_char_type(c));
    return c;
  }

 private:
  std::string& out_;
};

/// An input stream buffer over bytes in memory (no copy of them).
class ViewBuffer : public std::streambuf {
 public:
  explicit ViewBuffer(std::string_view bytes) {
    char* p = const_cast<char*>(bytes.data());  // read only: the get area is never written
    setg(p, p, p + bytes.size());
  }
};

/// The run statistics a checkpoint carries, in file order: one table for
/// writing and reading (`f` is called on each field).
template <class Stats, class F>
void for_each_stat(Stats& s, F&& f) {
  f(s.steps);
  f(s.sim_time);
  f(s.wall_physics);
  f(s.max_tracking_error);
  f(s.sum_sq_tracking_error);
  f(s.tracking_samples);
  f(s.canvas_contacts);
  f(s.well_contacts);
  f(s.water_contacts);
  f(s.rag_contacts);
  f(s.ferrule_contacts);
  f(s.max_contacts);
  f(s.effort_clamped_steps);
  f(s.first_effort_clamp_time);
  f(s.max_effort_demand);
  f(s.max_bristle_bend);
}

/// Stroke records field by field (no padding bytes in the file).
template <class Record, class F>
void for_each_record_field(Record& r, F&& f) {
  f(r.stroke);
  f(r.t_start);
  f(r.t_end);
  f(r.contact_steps);
  f(r.max_force);
  f(r.deposited);
  f(r.picked_up);
  f(r.load_before);
  f(r.load_after);
}
// A field added to StrokeRecord must be added above too.
static_assert(sizeof(StrokeRecord) == 72, "StrokeRecord changed: update for_each_record_field");

/// The mjData arrays that carry the integration state across a step (the
/// rest is recomputed by mj_step), and the two results of the last forward
/// pass that the tracking controller reads before the next step: qM (for
/// M * qdd_des) and qfrc_bias (docs/twin.md#control).
template <class F>
void for_each_state_array(const mjModel* m, mjData* d, F&& f) {
  f(d->qpos, m->nq);
  f(d->qvel, m->nv);
  f(d->act, m->na);
  f(d->ctrl, m->nu);
  f(d->qacc_warmstart, m->nv);
  f(d->qfrc_applied, m->nv);
  f(d->xfrc_applied, 6 * m->nbody);
  f(d->mocap_pos, 3 * m->nmocap);
  f(d->mocap_quat, 4 * m->nmocap);
  f(d->userdata, m->nuserdata);
}
template <class F>
void for_each_forward_result(const mjModel* m, mjData* d, F&& f) {
  f(d->qM, m->nM);
  f(d->qfrc_bias, m->nv);
}

}  // namespace

std::string encode_checkpoint(const CheckpointFile& c) {
  uLongf compressed_size = compressBound(static_cast<uLong>(c.state.size()));
  std::string compressed(compressed_size, '\0');
  // Level 1: the paint buffer is mostly runs of equal texels; faster levels lose little.
  if (compress2(reinterpret_cast<Bytef*>(compressed.data()), &compressed_size,
                reinterpret_cast<const Bytef*>(c.state.data()), static_cast<uLong>(c.state.size()), 1) != Z_OK)
    throw RuntimeFailure("checkpoint: zlib could not compress the state");
  compressed.resize(compressed_size);
  std::string out;
  put(out, kCheckpointMagic);
  put(out, kCheckpointVersion);
  put(out, static_cast<std::uint64_t>(c.extra.size()));
  out += c.extra;
  put(out, c.scene_digest);
  put(out, static_cast<std::uint64_t>(c.state.size()));
  put(out, static_cast<std::uint64_t>(compressed.size()));
  out += compressed;
  put(out, content_hash(out));
  return out;
}

CheckpointFile decode_checkpoint(std::string_view bytes, const std::string& file, std::size_t max_state) {
  Reader in(bytes);
  try {
    if (in.left() < 8 || in.get<std::uint32_t>() != kCheckpointMagic)
      throw InputError(file, "", "not a sfrida checkpoint");
    const auto version = in.get<std::uint32_t>();
    if (version != kCheckpointVersion)
      throw InputError(file, "version = " + std::to_string(version),
                       "unsupported checkpoint version (this program writes " + std::to_string(kCheckpointVersion) +
                           "): rerun without --resume");
    if (bytes.size() < 8 + sizeof(std::uint64_t) ||
        content_hash(bytes.substr(0, bytes.size() - 8)) !=
            Reader(bytes.substr(bytes.size() - 8)).get<std::uint64_t>())
      throw InputError(file, "", "corrupt checkpoint (truncated or damaged: its digest does not match)");
    CheckpointFile c;
    const auto extra_size = in.get<std::uint64_t>();
    c.extra = std::string(in.take(extra_size));
    c.scene_digest = in.get<std::uint64_t>();
    const auto state_size = in.get<std::uint64_t>();
    const auto compressed_size = in.get<std::uint64_t>();
    if (state_size > max_state)
      throw InputError(file, "state size = " + std::to_string(state_size),
                       "larger than this twin's state (" + std::to_string(max_state) + " bytes at most)");
    const std::string_view compressed = in.take(compressed_size);
    if (in.left() != 8) throw RuntimeFailure("trailing bytes");
    c.state.assign(state_size, '\0');
    uLongf got = static_cast<uLongf>(state_size);
    if (uncompress(reinterpret_cast<Bytef*>(c.state.data()), &got, reinterpret_cast<const Bytef*>(compressed.data()),
                   static_cast<uLong>(compressed.size())) != Z_OK ||
        got != state_size)
      throw RuntimeFailure("the compressed state does not decompress to its size");
    return c;
  } catch (const RuntimeFailure& e) {
    throw InputError(file, "", std::string("corrupt checkpoint: ") + e.what());
  }
}

// The state's layout (docs/twin.md#checkpoints): model sizes, time, the
// mjData arrays, paint, loads, per-bristle contact, statistics, stroke records.
constexpr std::size_t kModelSizes = 8;  // nq nv na nu nbody nmocap nuserdata nM, as int32

std::size_t Twin::checkpoint_state_size(std::size_t stroke_records) const {
  std::size_t bytes = kModelSizes * sizeof(std::int32_t) + sizeof(d_->time);
  const auto array = [&](const mjtNum*, int n) { bytes += sizeof(mjtNum) * static_cast<std::size_t>(n); };
  for_each_state_array(m_, d_, array);
  for_each_forward_result(m_, d_, array);
  bytes += paint_.saved_size() + load_.saved_size();
  bytes += deposition_.touched().size() * sizeof(char) + deposition_.centroid().size() * 2 * sizeof(double);
  for_each_stat(stats_, [&](const auto& field) { bytes += sizeof field; });
  return bytes + sizeof(std::uint64_t) + stroke_records * kRecordBytes;
}

std::string Twin::checkpoint_state() const {
  std::string s;
  s.reserve(checkpoint_state_size(stats_.strokes.size()));
  for (int n : {m_->nq, m_->nv, m_->na, m_->nu, m_->nbody, m_->nmocap, m_->nuserdata, m_->nM})
    put(s, static_cast<std::int32_t>(n));
  put(s, d_->time);
  const auto put_array = [&](const mjtNum* a, int n) {
    s.append(reinterpret_cast<const char*>(a), sizeof(mjtNum) * static_cast<std::size_t>(n));
  };
  for_each_state_array(m_, d_, put_array);
  for_each_forward_result(m_, d_, put_array);
  AppendBuffer append(s);
  std::ostream paint(&append);
  paint_.save(paint);
  load_.save(paint);
  for (char t : deposition_.touched()) put(s, t);
  for (const auto& p : deposition_.centroid()) {
    put(s, p.x());
    put(s, p.y());
  }
  for_each_stat(stats_, [&](const auto& field) { put(s, field); });
  put(s, static_cast<std::uint64_t>(stats_.strokes.size()));
  for (const auto& r : stats_.strokes) for_each_record_field(r, [&](const auto& field) { put(s, field); });
  static_assert(sizeof(std::declval<StrokeRecord>().stroke) + 8 * 8 == kRecordBytes);
  if (s.size() != checkpoint_state_size(stats_.strokes.size()))
    throw std::logic_error("Twin::checkpoint_state: the layout and checkpoint_state_size disagree");
  return s;
}

void Twin::restore_checkpoint_state(std::string_view state) {
  // Everything is checked before anything changes: a corrupt file changes nothing.
  // The size first: every part but the stroke records has this twin's size.
  const std::size_t fixed = checkpoint_state_size(0) - sizeof(std::uint64_t);
  if (state.size() < fixed + sizeof(std::uint64_t)) throw RuntimeFailure("truncated");
  const auto records = Reader(state.substr(fixed)).get<std::uint64_t>();
  if (records > kMaxStrokeRecords || state.size() != checkpoint_state_size(records))
    throw RuntimeFailure("bad stroke record count");
  Reader in(state);
  for (int n : {m_->nq, m_->nv, m_->na, m_->nu, m_->nbody, m_->nmocap, m_->nuserdata, m_->nM})
    if (in.get<std::int32_t>() != n) throw RuntimeFailure("the model's sizes differ");
  const double time = in.get<double>();
  const std::size_t at_arrays = in.offset();
  std::size_t array_bytes = 0;
  const auto count = [&](const mjtNum*, int n) { array_bytes += sizeof(mjtNum) * static_cast<std::size_t>(n); };
  for_each_state_array(m_, d_, count);
  for_each_forward_result(m_, d_, count);
  const std::size_t at_paint = at_arrays + array_bytes, at_load = at_paint + paint_.saved_size();
  paint_.check_saved(state.substr(at_paint));
  load_.check_saved(state.substr(at_load));

  // Commit: the integration state, a forward pass for the derived quantities
  // (positions for the cameras), then the last step's forward results and
  // warm start as they were, so that the next step is the uninterrupted run's.
  d_->time = time;
  Reader arrays(state.substr(at_arrays, array_bytes));
  const auto write_array = [&](mjtNum* a, int n) {
    const std::string_view b = arrays.take(sizeof(mjtNum) * static_cast<std::size_t>(n));
    if (n > 0) std::memcpy(a, b.data(), b.size());
  };
  for_each_state_array(m_, d_, write_array);
  mj_forward(m_, d_);
  arrays = Reader(state.substr(at_arrays, array_bytes));
  for_each_state_array(m_, d_, write_array);
  for_each_forward_result(m_, d_, write_array);
  ViewBuffer view(state.substr(at_paint));
  std::istream paint(&view);
  paint_.load(paint);
  load_.load(paint);
  in = Reader(state.substr(at_load + load_.saved_size()));
  for (char& t : deposition_.touched()) t = in.get<char>();
  for (auto& p : deposition_.centroid()) {
    p.x() = in.get<double>();
    p.y() = in.get<double>();
  }
  TwinStats stats;
  for_each_stat(stats, [&](auto& field) { field = in.get<std::decay_t<decltype(field)>>(); });
  (void)in.get<std::uint64_t>();  // the record count, read above
  stats.strokes.resize(records);
  for (auto& r : stats.strokes) for_each_record_field(r, [&](auto& field) { field = in.get<std::decay_t<decltype(field)>>(); });
  stats_ = std::move(stats);
}

CheckpointFile Twin::checkpoint(const std::string& extra) const {
  return {extra, content_hash(xml_), checkpoint_state()};
}

void Twin::save_checkpoint(const std::filesystem::path& path, const std::string& extra) const {
  write_file_atomic(path, encode_checkpoint(checkpoint(extra)));
}

std::string Twin::load_checkpoint(const std::filesystem::path& path,
                                  const std::function<void(const std::string& extra)>& accept) {
  const std::string file = path.string();
  const std::string bytes = read_file(path);
  // This twin's state with the most stroke records a checkpoint may hold.
  const std::size_t max_state = checkpoint_state_size(kMaxStrokeRecords);
  const CheckpointFile c = decode_checkpoint(bytes, file, max_state);
  if (accept) accept(c.extra);
  if (c.scene_digest != content_hash(xml_))
    throw InputError(file, "scene", "the checkpoint was written for another scene (scene.xml differs)");
  try {
    restore_checkpoint_state(c.state);
  } catch (const RuntimeFailure& e) {
    throw InputError(file, "", std::string("corrupt checkpoint: ") + e.what());
  }
  return c.extra;
}

}  // namespace sfrida::sim

#include "sfrida/motion/trajectory_file.hpp"

#include <cmath>
#include <string>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/core/json_io.hpp"

namespace sfrida::sim {
namespace {

constexpr const char* kFormat = "sfrida.trajectory";
constexpr int kVersion = 1;

// The units of every quantity in the file, written into it so a reader needs no docs
// (docs/trajectory.md#sfridatrajectory-v1); a reader accepts exactly these.
nlohmann::json units() {
  return {{"t", "s"},          {"rate", "Hz"},     {"duration", "s"},  {"start", "s"}, {"end", "s"},
          {"q", "rad"},        {"qd", "rad/s"},    {"tcp", "m (x, y, z in W), unit quaternion (w, x, y, z)"}};
}

bool known_kind(const std::string& k) {
  return k == "travel" || k == "stroke" || k == "dip" || k == "water" || k == "rag";
}

/// A row of exactly n finite numbers at `path`.
std::vector<double> row(const nlohmann::json& j, std::size_t n, const std::string& file, const std::string& path) {
  if (!j.is_array() || j.size() != n)
    throw InputError(file, path, "must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!j[i].is_number() || !std::isfinite(j[i].get<double>()))
      throw InputError(file, path + "[" + std::to_string(i) + "]", "must be a finite number");
    out[i] = j[i].get<double>();
  }
  return out;
}

}  // namespace

nlohmann::json to_json(const TrajectoryFile& traj) {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["robot"] = traj.robot;
  j["plan"] = traj.plan;
  j["rate"] = traj.rate;
  j["duration"] = traj.duration;
  j["joint_names"] = traj.joint_names;
  j["units"] = units();
  j["strokes"] = traj.strokes;
  j["dips"] = traj.dips;
  j["cleanings"] = traj.cleanings;
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : traj.segments)
    segs.push_back({{"kind", s.kind}, {"index", s.index}, {"start", s.start}, {"end", s.end}});
  j["segments"] = segs;
  // Samples as columns: one row per sample keeps the file compact and greppable.
  nlohmann::json t = nlohmann::json::array(), seg = nlohmann::json::array(), q = nlohmann::json::array(),
                 qd = nlohmann::json::array(), tcp = nlohmann::json::array();
  for (const auto& s : traj.samples) {
    t.push_back(s.t);
    seg.push_back(s.segment);
    q.push_back(s.q);
    qd.push_back(s.qd);
    tcp.push_back(s.tcp);
  }
  j["samples"] = {{"t", t}, {"segment", seg}, {"q", q}, {"qd", qd}, {"tcp", tcp}};
  return j;
}

TrajectoryFile trajectory_from_json(const nlohmann::json& j, const std::string& file) {
  JsonObjectReader r(j, file, "");
  r.expect_format(kFormat, kVersion);
  TrajectoryFile out;
  out.robot = r.string("robot");
  out.plan = r.string_or("plan", "");
  out.rate = r.number("rate", 1.0, 10000.0, "Hz");
  out.duration = r.number("duration", 0.0, 1e7, "s");
  const nlohmann::json& names = r.raw("joint_names");
  if (!names.is_array() || names.empty() || names.size() > 16)
    r.fail("joint_names", "must be an array of 1..16 names");
  for (const auto& n : names) {
    if (!n.is_string()) r.fail("joint_names", "every name must be a string");
    out.joint_names.push_back(n.get<std::string>());
  }
  const std::size_t dof = out.joint_names.size();
  if (r.has("units") && r.raw("units") != units())
    r.fail("units", "must be " + units().dump() + " (the units this program writes)");
  out.strokes = static_cast<int>(r.integer("strokes", 0, 1000000));
  out.dips = static_cast<int>(r.integer("dips", 0, 1000000));
  out.cleanings = static_cast<int>(r.integer("cleanings", 0, 1000000));
  auto segs = r.objects("segments");
  for (std::size_t i = 0; i < segs.size(); ++i) {
    auto& s = segs[i];
    TrajectorySegment seg;
    seg.kind = s.string("kind");
    if (!known_kind(seg.kind)) s.fail("kind", "must be travel, stroke, dip, water or rag");
    seg.index = static_cast<int>(s.integer("index", -1, 1000000));
    seg.start = s.number("start", 0.0, 1e7, "s");
    seg.end = s.number("end", seg.start, 1e7, "s");
    s.finish();
    out.segments.push_back(seg);
  }
  auto samples = r.object("samples");
  const nlohmann::json& t = samples.raw("t");
  const nlohmann::json& seg = samples.raw("segment");
  const nlohmann::json& q = samples.raw("q");
  const nlohmann::json& qd = samples.raw("qd");
  const nlohmann::json& tcp = samples.raw("tcp");
  if (!t.is_array()) samples.fail("t", "must be an array");
  const std::size_t n = t.size();
  for (const auto* col : {&seg, &q, &qd, &tcp})
    if (!col->is_array() || col->size() != n)
      throw InputError(file, samples.path_of("t"), "every sample column must have " + std::to_string(n) + " entries");
  out.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::string at = "[";  // built piecewise: GCC 12 warns falsely (-Wrestrict) on "[" + s
    at += std::to_string(i);
    at += ']';
    auto& s = out.samples[i];
    if (!t[i].is_number() || !std::isfinite(t[i].get<double>()) || (i > 0 && t[i].get<double>() < out.samples[i - 1].t))
      throw InputError(file, samples.path_of("t") + at, "must be a finite, non-decreasing time");
    s.t = t[i].get<double>();
    if (!seg[i].is_number_integer() || seg[i].get<long>() < 0 || seg[i].get<std::size_t>() >= out.segments.size())
      throw InputError(file, samples.path_of("segment") + at, "must index segments");
    s.segment = seg[i].get<int>();
    s.q = row(q[i], dof, file, samples.path_of("q") + at);
    s.qd = row(qd[i], dof, file, samples.path_of("qd") + at);
    const auto pose = row(tcp[i], 7, file, samples.path_of("tcp") + at);
    std::copy(pose.begin(), pose.end(), s.tcp.begin());
  }
  samples.finish();
  r.finish();
  return out;
}

TrajectoryFile read_trajectory(const std::filesystem::path& path) {
  return trajectory_from_json(parse_json_file(path), path.string());
}

void write_trajectory(const std::filesystem::path& path, const TrajectoryFile& traj) {
  write_json_atomic(path, to_json(traj));
}

}  // namespace sfrida::sim

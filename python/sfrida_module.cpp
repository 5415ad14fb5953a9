// The `sfrida` Python module (docs/python.md): plans in and out, the stroke
// model's renderer, the planner with the same options (and the same code
// path) as `sfrida plan`, the encoders. Images are HxWx3 numpy arrays;
// InputError becomes sfrida.InputError (a ValueError), RuntimeFailure
// sfrida.RuntimeFailure (a RuntimeError). The GIL is released while planning.
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cmath>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <filesystem>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "common/sfrida_app.hpp"
#include "common/stop_signal.hpp"
#include "plan/plan_setup.hpp"
#include "sfrida/core/error.hpp"
#include "sfrida/guidance/audio_clip.hpp"
#include "sfrida/guidance/emotion_model.hpp"
#include "sfrida/guidance/sound_encoder.hpp"
#include "sfrida/stroke/plan.hpp"
#include "sfrida/stroke/render.hpp"
#include "plan/plugin_models.hpp"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace sfrida::python {
namespace {

using FloatImage = py::array_t<float, py::array::c_style>;

FloatImage to_numpy(const Image& image) {
  FloatImage out({image.height, image.width, 3});
  float* p = out.mutable_data();
  for (std::size_t i = 0; i < image.size(); ++i) p[i] = static_cast<float>(image.rgb[i]);
  return out;
}

// HxWx3 uint8 (0..255) or float (0..1) -> Image.
Image from_numpy(const py::array& array, const char* what) {
  if (array.ndim() != 3 || array.shape(2) != 3)
    throw InputError(what, "shape", "must be an H x W x 3 array (got " + std::to_string(array.ndim()) + " dimensions)");
  const int h = static_cast<int>(array.shape(0)), w = static_cast<int>(array.shape(1));
  if (h < 1 || w < 1) throw InputError(what, "shape", "is empty");
  Image image(w, h);
  if (py::isinstance<py::array_t<std::uint8_t>>(array)) {
    const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
    for (std::size_t i = 0; i < image.size(); ++i) image.rgb[i] = a.data()[i] / 255.0;
  } else {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(array);
    if (!a) throw InputError(what, "dtype", "must be uint8 or floating point");
    for (std::size_t i = 0; i < image.size(); ++i) {
      const double x = a.data()[i];
      if (!std::isfinite(x) || x < 0.0 || x > 1.0)
        throw InputError(what, "value", format_number(x) + ": a float image must lie in [0, 1]");
      image.rgb[i] = x;
    }
  }
  return image;
}

// Keywords -> the command's long options, so Python and the CLI read them
// through the same code: "--name value", underscores become dashes, True is
// a flag where the command has flags (`takes_flags`; sfrida plan's options
// all take values), and `iterations` is `--iters` (calibrate's old spelling).
std::vector<std::string> command_options(const std::string& who, const py::kwargs& kwargs, bool takes_flags = true) {
  std::vector<std::string> args;
  for (const auto& [key, value] : kwargs) {
    std::string name = py::str(key);
    std::replace(name.begin(), name.end(), '_', '-');
    if (name == "iterations") name = "iters";
    if (py::isinstance<py::bool_>(value)) {
      if (!takes_flags) throw InputError(who, std::string(py::str(key)), "takes a value, not a boolean");
      if (!value.cast<bool>()) throw InputError(who, std::string(py::str(key)), "is a flag: pass True or leave it out");
      args.push_back("--" + name);
      continue;
    }
    args.push_back("--" + name);
    args.push_back(py::isinstance<py::float_>(value) ? format_number(value.cast<double>()) : std::string(py::str(value)));
  }
  return args;
}

struct PlanOutput {
  planner::Plan plan;
  Image planned, initial;
  std::vector<double> loss_curve;
};

PlanOutput run_plan(py::object target, const py::kwargs& kwargs, const py::object& progress) {
  std::vector<std::string> args = command_options("sfrida.plan", kwargs, false);
  fs::path scratch;
  if (!target.is_none()) {
    args.push_back("--target");
    if (py::isinstance<py::array>(target)) {
      // An array goes through an 8-bit PNG, as a file would (uint8 arrays exactly).
      const Image image = from_numpy(target.cast<py::array>(), "sfrida.plan(target=...)");
      scratch = fs::temp_directory_path() / ("sfrida_py_" + std::to_string(::getpid()));
      fs::create_directories(scratch);
      write_png(scratch / "target.png", image);
      args.push_back((scratch / "target.png").string());
    } else {
      args.push_back(py::str(target));
    }
  }
  CLI::App app("sfrida.plan");
  const auto cli = app::add_plan_options(&app);
  std::vector<std::string> reversed(args.rbegin(), args.rend());
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    throw InputError("sfrida.plan", "options", e.what());
  }
  PlanOutput out;
  try {
    const app::PlanSetup setup = app::prepare_plan(*cli, "plan");
    planner::PlanProgress report;
    if (!progress.is_none())
      report = [&progress](int done, int total, double loss) {
        py::gil_scoped_acquire gil;
        progress(done, total, loss);
      };
    planner::PlanResult result;
    {
      py::gil_scoped_release release;
      result = planner::optimize_plan(setup.objective, setup.options, setup.model, setup.background, report);
    }
    out.plan = std::move(result.plan);
    out.planned = std::move(result.planned);
    out.initial = std::move(result.initial);
    for (const auto& s : result.curve) out.loss_curve.push_back(s.total);
  } catch (...) {
    if (!scratch.empty()) fs::remove_all(scratch);
    throw;
  }
  if (!scratch.empty()) fs::remove_all(scratch);
  return out;
}

FloatImage render_plan(const planner::Plan& plan, int width, const std::string& brush_model) {
  if (width < 8 || width > 4096) throw InputError("sfrida.render", "width = " + std::to_string(width), "must be in [8, 4096]");
  const planner::BrushModel model = brush_model.empty() ? planner::BrushModel{} : planner::read_brush_model(brush_model);
  const auto raster = CanvasRaster::with_width(plan.canvas, width);
  Image painted;
  {
    py::gil_scoped_release release;
    painted = planner::StrokeRenderer(raster, model).render(plan.strokes, Image(raster.width_px, raster.height_px));
  }
  return to_numpy(painted);
}

py::dict encode_audio(const std::string& path, const std::string& model) {
  const planner::AudioClip clip = planner::read_audio(path);
  py::dict d;
  d["source"] = path;
  d["duration_s"] = clip.duration_s();
  if (model.empty()) {
    const planner::CrossModalAudioEncoder enc;
    d["encoder"] = "analytic cross-modal axes";
    d["axes"] = enc.axes();
    d["embedding"] = enc.encode(clip);
    return d;
  }
  // Through the plug-in module, as the program loads it (libtorch is opened
  // only now: docs/plugins.md#the-plug-in-module).
  app::PluginOptions options;
  options.audio_encoder = model;
  const app::PluginModels m = app::load_plugin_models(options, 0);
  d["encoder"] = m.audio_encoder_name;
  d["axes"] = m.audio_encoder->axes();
  d["embedding"] = m.audio_encoder->encode(clip);
  return d;
}

py::dict encode_emotion(const py::array& image, const std::string& model) {
  const Image img = from_numpy(image, "sfrida.encode_emotion(image)");
  planner::EmotionVector e{};
  if (model.empty()) {
    e = planner::ColorEmotionModel().predict(img);
  } else {
    app::PluginOptions options;
    options.emotion_model = model;
    e = app::load_plugin_models(options, 0).emotion->predict(img);
  }
  py::dict d;
  for (int i = 0; i < planner::kEmotionCount; ++i)
    d[py::str(std::string(planner::emotion_names()[static_cast<std::size_t>(i)]))] = e[static_cast<std::size_t>(i)];
  return d;
}

std::vector<double> encode_image(const py::array& image, const std::string& model) {
  const Image img = from_numpy(image, "sfrida.encode_image(image)");
  if (model.empty()) return planner::CrossModalImageEncoder().encode(img);
  app::PluginOptions options;
  options.image_encoder = model;
  return app::load_plugin_models(options, 0).image_encoder->encode(img);
}

// Runs `sfrida ARGS` through the program's own command line
// (apps/common/sfrida_app.hpp): the same options, checks and outputs as the
// CLI. The GIL is released meanwhile. The command installs its SIGINT/SIGTERM
// handlers (a Ctrl-C stops the run cleanly, docs/reliability.md#signals);
// Python's are put back afterwards.
void run_command(const std::string& who, std::vector<std::string> args) {
  struct sigaction old_int {}, old_term {};
  sigaction(SIGINT, nullptr, &old_int);
  sigaction(SIGTERM, nullptr, &old_term);
  const auto restore = [&] {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  };
  const std::unique_ptr<CLI::App> app = app::make_sfrida_app();
  std::reverse(args.begin(), args.end());
  try {
    py::gil_scoped_release release;
    app->parse(args);
  } catch (const CLI::ParseError& e) {
    restore();
    throw InputError(who, "options", e.what());
  } catch (...) {
    restore();
    throw;
  }
  restore();
}

py::object read_json_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return py::module_::import("json").attr("loads")(text);
}

// A folder for a run the caller gave no `out` for; removed when done.
struct ScratchFolder {
  fs::path path;
  explicit ScratchFolder(const std::string& what) {
    char name[] = "/tmp/sfrida_py_XXXXXX";
    if (::mkdtemp(name) == nullptr) throw RuntimeFailure("cannot make a temporary folder for " + what);
    path = name;
  }
  ~ScratchFolder() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The twin as Python sees it: robot and brush chosen once, then plans executed.
struct PyTwin {
  std::string robot, brush;

  // `sfrida execute --plan P --out OUT --no-video --quiet [options]`: the
  // canvas (canvas.png) and report.json of the run.
  // `plan`: a Plan (written to a temporary file, which report.json's
  // inputs.plan then names) or the path of a plan file.
  py::tuple execute(const py::object& plan, const std::string& out, const py::kwargs& kwargs) const {
    std::optional<ScratchFolder> scratch;
    if (out.empty()) scratch.emplace("Twin.execute");
    const fs::path dir = out.empty() ? scratch->path / "run" : fs::path(out);
    const bool given_file = !py::isinstance<planner::Plan>(plan);
    const fs::path plan_file = given_file ? fs::path(std::string(py::str(plan)))
                                          : (out.empty() ? scratch->path : fs::temp_directory_path()) /
                                                ("sfrida_py_plan_" + std::to_string(::getpid()) + ".json");
    if (!given_file) planner::write_plan(plan_file, plan.cast<const planner::Plan&>());
    std::vector<std::string> args = {"execute", "--plan", plan_file.string(), "--out", dir.string(), "--robot", robot,
                                     "--quiet"};
    if (!brush.empty()) args.insert(args.end(), {"--brush", brush});
    const bool video = kwargs.contains("video") && kwargs["video"].cast<bool>();
    py::kwargs rest;
    for (const auto& [key, value] : kwargs)
      if (std::string(py::str(key)) != "video") rest[key] = value;
    if (!video) args.push_back("--no-video");
    for (auto& a : command_options("Twin.execute", rest)) args.push_back(std::move(a));
    try {
      run_command("Twin.execute", args);
    } catch (...) {
      if (!given_file) fs::remove(plan_file);
      throw;
    }
    if (!given_file) fs::remove(plan_file);
    return py::make_tuple(to_numpy(read_image(dir / "canvas.png")), read_json_file(dir / "report.json"));
  }
};

// `sfrida calibrate --brush B --out OUT --quiet [options]`: report.json of the fit.
py::object calibrate(const std::string& brush, const std::string& out, const py::kwargs& kwargs) {
  if (brush.empty()) throw InputError("sfrida.calibrate", "brush", "is required (models/brushes/NAME.json)");
  if (out.empty()) throw InputError("sfrida.calibrate", "out", "is required (the folder of brush_model.json)");
  std::vector<std::string> args = {"calibrate", "--brush", brush, "--out", out, "--quiet"};
  for (auto& a : command_options("sfrida.calibrate", kwargs)) args.push_back(std::move(a));
  run_command("sfrida.calibrate", args);
  return read_json_file(fs::path(out) / "report.json");
}

py::dict stroke_dict(const planner::Stroke& s) {
  py::dict d;
  d["x"] = s.x;
  d["y"] = s.y;
  d["angle"] = s.angle;
  d["length"] = s.length;
  d["bend"] = s.bend;
  d["z"] = s.z;
  d["alpha"] = s.alpha;
  d["color"] = std::vector<double>{s.color.r, s.color.g, s.color.b};
  d["palette_index"] = s.palette_index ? py::object(py::int_(*s.palette_index)) : py::none();
  return d;
}

}  // namespace
}  // namespace sfrida::python

PYBIND11_MODULE(sfrida, m) {
  using namespace sfrida;
  using namespace sfrida::python;
  m.doc() = "sfrida: the S-FRIDA planner (docs/python.md)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<RuntimeFailure> runtime_failure(m, "RuntimeFailure", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(input_error.ptr(), e.what());
    } catch (const RuntimeFailure& e) {
      PyErr_SetString(runtime_failure.ptr(), e.what());
    } catch (const app::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
#ifdef SFRIDA_HAS_TORCH
  m.attr("with_torch") = true;
#else
  m.attr("with_torch") = false;
#endif

  py::class_<planner::Plan>(m, "Plan", "A painting plan (sfrida.plan v1)")
      .def_static("load", [](const std::string& path) { return planner::read_plan(path); }, py::arg("path"))
      .def("save", [](const planner::Plan& p, const std::string& path) { planner::write_plan(path, p); }, py::arg("path"))
      .def("to_json", [](const planner::Plan& p) { return planner::to_json(p).dump(2); })
      .def_static("from_json",
                  [](const std::string& text) {
                    nlohmann::json j;
                    try {
                      j = nlohmann::json::parse(text);
                    } catch (const nlohmann::json::exception& e) {
                      throw InputError("Plan.from_json", "", std::string("not valid JSON (") + e.what() + ")");
                    }
                    return planner::plan_from_json(j, "Plan.from_json");
                  })
      .def("__len__", [](const planner::Plan& p) { return p.strokes.size(); })
      .def_property_readonly("seed", [](const planner::Plan& p) { return p.seed; })
      .def_property_readonly("brush", [](const planner::Plan& p) { return p.brush; })
      .def_property_readonly("canvas", [](const planner::Plan& p) { return py::make_tuple(p.canvas.width, p.canvas.height); })
      .def_property_readonly("palette",
                             [](const planner::Plan& p) {
                               std::vector<std::vector<double>> out;
                               for (const auto& c : p.palette) out.push_back({c.r, c.g, c.b});
                               return out;
                             })
      .def_property_readonly("strokes",
                             [](const planner::Plan& p) {
                               py::list out;
                               for (const auto& s : p.strokes) out.append(stroke_dict(s));
                               return out;
                             })
      .def("__eq__", [](const planner::Plan& a, const planner::Plan& b) { return a == b; });

  m.def(
      "plan",
      [](py::object target, py::object progress, py::kwargs kwargs) {
        PlanOutput out = run_plan(std::move(target), kwargs, progress);
        py::dict d;
        d["plan"] = out.plan;
        d["planned"] = to_numpy(out.planned);
        d["initial"] = to_numpy(out.initial);
        d["loss"] = out.loss_curve;
        return d;
      },
      py::arg("target") = py::none(), py::kw_only(), py::arg("progress") = py::none(),
      "Plans strokes: the options of `sfrida plan` as keywords (strokes=, iters=, seed=, width=, audio=, "
      "emotion=, text=, image_encoder=, ...). target: a path or an HxWx3 array. Returns a dict with plan, "
      "planned and initial (HxWx3 float32) and loss (the loss curve).");
  py::class_<PyTwin>(m, "Twin", "The MuJoCo twin: an xArm with a compliant brush over the canvas (docs/twin.md)")
      .def(py::init([](const std::string& robot, const std::string& brush) { return PyTwin{robot, brush}; }),
           py::arg("robot") = "xarm7", py::arg("brush") = "",
           "robot: xarm7 or xarm6; brush: a brush spec (models/brushes/NAME.json; default: the plan's brush). "
           "The models folder is found as the program finds it (SFRIDA_MODELS_DIR, else the source tree's).")
      .def("execute", &PyTwin::execute, py::arg("plan"), py::kw_only(), py::arg("out") = "",
           "Executes the plan (a Plan or a plan file's path) on the twin, as `sfrida execute` (the same code): "
           "returns (canvas, report), the "
           "registered top photo as HxWx3 float32 and report.json as a dict. out: the run folder to keep "
           "(default: a temporary one, removed); video=True writes video.mp4; other keywords are execute's "
           "options (checkpoint_every=, video_fps=, ...).");
  m.def("calibrate", &calibrate, py::kw_only(), py::arg("brush"), py::arg("out"),
        "Calibrates the stroke model on the twin, as `sfrida calibrate` (the same code): paints the "
        "calibration set, fits brush_model.json into out and returns report.json as a dict. Other keywords "
        "are calibrate's options (grid_size=, iterations=, heldout=, seed=, painter=, ...).");
  m.def("render", &render_plan, py::arg("plan"), py::arg("width") = 256, py::arg("brush_model") = "",
        "The plan through the planner's stroke model over white: HxWx3 float32 in [0, 1].");
  m.def(
      "read_image", [](const std::string& path) { return to_numpy(read_image(path)); }, py::arg("path"),
      "An image file as HxWx3 float32 in [0, 1] (OpenCV's reader, as the CLI reads targets).");
  m.def(
      "write_png", [](const std::string& path, const py::array& image) { write_png(path, from_numpy(image, "sfrida.write_png(image)")); },
      py::arg("path"), py::arg("image"), "Writes an HxWx3 array as an 8-bit PNG (rounded), atomically.");
  m.def("encode_audio", &encode_audio, py::arg("path"), py::arg("model") = "",
        "What an audio encoder hears: the analytic axes, or a TorchScript audio encoder M.pt.");
  m.def("encode_image", &encode_image, py::arg("image"), py::arg("model") = "",
        "Image embedding: the analytic axes, or a TorchScript image encoder M.pt.");
  m.def("encode_emotion", &encode_emotion, py::arg("image"), py::arg("model") = "",
        "The nine ArtEmis emotion scores of an image: analytic E_img, or a TorchScript classifier M.pt.");
}

// The one source that includes libtorch (docs/plugins.md#build): loading,
// checking and running TorchScript plug-ins, forward and through autograd.
#include "sfrida/torch_guidance/torch_models.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <optional>
#include <sstream>

#include <dlfcn.h>

#include <torch/script.h>
#include <torch/torch.h>

#include "sfrida/core/error.hpp"
#include "sfrida/torch_guidance/log_mel.hpp"

namespace sfrida::planner {

namespace detail {

struct TorchModel {
  std::filesystem::path file;
  ModelSidecar sidecar;
  torch::jit::Module module;
  torch::Dtype dtype{torch::kFloat32};
  std::mutex mutex;  // Module::forward is not const; one evaluation at a time
};

}  // namespace detail

namespace {

using detail::TorchModel;

// The line of a libtorch message that says what went wrong: the
// interpreter's "RuntimeError: ..." when there is one (the rest is a C++ or
// TorchScript trace), else the first line.
std::string first_line(const std::string& text) {
  const auto at = text.rfind("RuntimeError: ");
  const std::size_t begin = at == std::string::npos ? 0 : at + 14;
  std::string line = text.substr(begin, text.find('\n', begin) - begin);
  if (line.size() > 300) line = line.substr(0, 297) + "...";
  return line;
}

std::string shape_text(const torch::Tensor& t) {
  std::ostringstream s;
  s << t.sizes();
  return s.str();
}

torch::Dtype parameter_dtype(const torch::jit::Module& module) {
  for (const auto& p : module.parameters()) return p.scalar_type();
  return torch::kFloat32;
}

std::shared_ptr<TorchModel> load_model(const std::filesystem::path& file, ModelKind kind) {
  make_torch_deterministic();
  auto m = std::make_shared<TorchModel>();
  m->file = file;
  if (!std::filesystem::is_regular_file(file)) throw InputError(file.string(), "", "model file not found");
  m->sidecar = read_model_sidecar(file, kind);
  try {
    m->module = torch::jit::load(file.string(), torch::kCPU);
  } catch (const std::exception& e) {
    throw InputError(file.string(), "", "not a loadable TorchScript model (" + first_line(e.what()) + ")");
  }
  m->module.eval();
  // The planner needs d(loss)/d(painting) only: without this, every backward
  // pass would also compute (and accumulate) a gradient for every weight,
  // about as much work again for a large model.
  for (torch::Tensor p : m->module.parameters()) p.requires_grad_(false);
  m->dtype = parameter_dtype(m->module);
  if (m->dtype != torch::kFloat32 && m->dtype != torch::kFloat64)
    throw InputError(file.string(), "", "parameters must be float32 or float64");
  return m;
}

// Runs the module on `input` (a batch of n); checks that it returns a finite
// n x output_dim tensor.
torch::Tensor run(TorchModel& m, const torch::Tensor& input, const std::string& input_meaning) {
  torch::IValue out;
  try {
    out = m.module.forward({input});
  } catch (const std::exception& e) {
    throw InputError(m.file.string(), "input",
                     "the model does not take a " + shape_text(input) + " tensor (" + input_meaning +
                         ", from " + m.sidecar.file.string() + "): " + first_line(e.what()));
  }
  if (!out.isTensor()) throw InputError(m.file.string(), "output", "the model must return one tensor");
  torch::Tensor y = out.toTensor();
  const int dim = m.sidecar.output_dim;
  const std::int64_t n = input.size(0);
  if (y.dim() != 2 || y.size(0) != n || y.size(1) != dim)
    throw InputError(m.file.string(), "output",
                     n == 1 ? "shape " + shape_text(y) + ", the sidecar's output_dim says [1, " + std::to_string(dim) + "]"
                            : "shape " + shape_text(y) + " for a batch of " + std::to_string(n) +
                                  " --augs views, not [" + std::to_string(n) + ", " + std::to_string(dim) +
                                  "] (export the model with a free batch dimension)");
  if (!torch::isfinite(y).all().item<bool>())
    throw InputError(m.file.string(), "output", "not finite (NaN or infinity) for this input");
  return y;
}

std::vector<double> to_vector(const torch::Tensor& t) {
  const torch::Tensor d = t.detach().to(torch::kFloat64).contiguous().reshape({-1});
  return {d.data_ptr<double>(), d.data_ptr<double>() + d.numel()};
}

// Painting (H x W x 3 doubles) -> 1 x 3 x h x w in [0, 1] at the model's
// input size: bilinear resize with antialiasing (a box-like low-pass when
// shrinking). `leaf` receives the tensor the gradient lands on.
torch::Tensor model_pixels(const TorchModel& m, const Image& image, bool grad, torch::Tensor* leaf) {
  if (image.width < 1 || image.height < 1 || image.size() != 3u * image.width * image.height)
    throw std::invalid_argument("torch plug-in: image of inconsistent size");
  torch::Tensor pixels = torch::from_blob(const_cast<double*>(image.rgb.data()), {image.height, image.width, 3},
                                          torch::kFloat64)
                             .clone();
  if (grad) pixels.requires_grad_(true);
  if (leaf) *leaf = pixels;
  torch::Tensor x = pixels.permute({2, 0, 1}).unsqueeze(0).to(m.dtype);
  const auto& in = m.sidecar.image;
  if (image.width != in.width || image.height != in.height)
    x = torch::nn::functional::interpolate(x, torch::nn::functional::InterpolateFuncOptions()
                                                  .size(std::vector<int64_t>{in.height, in.width})
                                                  .mode(torch::kBilinear)
                                                  .align_corners(false)
                                                  .antialias(true));
  return x;
}

// The views of x (1 x 3 x h x w) -> N x 3 x h x w, bilinear, white outside
// the painting (FRIDA's fill=1): sampling x - 1 with zero padding, plus 1.
torch::Tensor augmented_views(const TorchModel& m, const torch::Tensor& x, const std::vector<AugmentedView>& views) {
  const auto& in = m.sidecar.image;
  const auto n = static_cast<std::int64_t>(views.size());
  std::vector<double> grids;
  grids.reserve(views.size() * 2u * static_cast<std::size_t>(in.width) * in.height);
  for (const AugmentedView& v : views) {
    const std::vector<double> g = sampling_grid(v, in.width, in.height);
    grids.insert(grids.end(), g.begin(), g.end());
  }
  const torch::Tensor grid =
      torch::from_blob(grids.data(), {n, in.height, in.width, 2}, torch::kFloat64).to(m.dtype).clone();
  namespace F = torch::nn::functional;
  return F::grid_sample(x.expand({n, -1, -1, -1}) - 1.0, grid,
                        F::GridSampleFuncOptions().mode(torch::kBilinear).padding_mode(torch::kZeros).align_corners(false)) +
         1.0;
}

torch::Tensor normalised(const TorchModel& m, const torch::Tensor& x) {
  const auto& in = m.sidecar.image;
  const auto opts = torch::TensorOptions().dtype(m.dtype);
  const torch::Tensor mean = torch::tensor({in.mean[0], in.mean[1], in.mean[2]}, opts).reshape({1, 3, 1, 1});
  const torch::Tensor std = torch::tensor({in.std[0], in.std[1], in.std[2]}, opts).reshape({1, 3, 1, 1});
  return (x - mean) / std;
}

// Forward, then (when loss_grad is given) the loss's gradient through
// autograd into grad_image. `softmax`: the values are softmax(output).
// With `views`, the model scores the batch of views: loss_grad is called
// once per view and the mean of their gradients goes back; the values
// returned are the mean over the views.
std::vector<double> image_pass(TorchModel& m, const Image& image, bool softmax, const EmbeddingLossGrad* loss_grad,
                               double scale, std::span<double> grad_image, const std::vector<AugmentedView>& views = {}) {
  std::lock_guard lock(m.mutex);
  const bool grad = loss_grad != nullptr;
  std::optional<torch::NoGradGuard> no_grad;
  if (!grad) no_grad.emplace();
  torch::Tensor leaf;
  torch::Tensor x = model_pixels(m, image, grad, &leaf);
  std::string meaning = "1 x 3 x input.height x input.width";
  if (!views.empty()) {
    x = augmented_views(m, x, views);
    meaning = std::to_string(views.size()) + " x 3 x input.height x input.width: a batch of --augs views";
  }
  torch::Tensor y = run(m, normalised(m, x), meaning).to(torch::kFloat64);
  if (softmax) y = torch::softmax(y, 1);
  const std::vector<double> rows = to_vector(y);
  const std::size_t n = static_cast<std::size_t>(y.size(0)), dim = static_cast<std::size_t>(y.size(1));
  std::vector<double> mean(dim, 0.0);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < dim; ++j) mean[j] += rows[k * dim + j] / static_cast<double>(n);
  if (!grad) return mean;
  if (grad_image.size() != image.size()) throw std::invalid_argument("torch plug-in: grad_image size");
  std::vector<double> drows(rows.size());
  for (std::size_t k = 0; k < n; ++k) {
    const std::vector<double> row(rows.begin() + static_cast<std::ptrdiff_t>(k * dim),
                                  rows.begin() + static_cast<std::ptrdiff_t>((k + 1) * dim));
    const std::vector<double> d = (*loss_grad)(row);
    if (d.size() != dim) throw std::invalid_argument("torch plug-in: loss gradient size");
    for (std::size_t j = 0; j < dim; ++j) drows[k * dim + j] = d[j] / static_cast<double>(n);
  }
  y.backward(torch::from_blob(drows.data(), y.sizes(), torch::kFloat64).clone());
  const torch::Tensor g = leaf.grad().contiguous();
  const double* gp = g.data_ptr<double>();
  for (std::size_t i = 0; i < grad_image.size(); ++i) grad_image[i] += scale * gp[i];
  return mean;
}

// A probe forward on a mid-grey image at the model's own input size (and,
// with `views`, on a batch of that many views of it).
void probe_image_model(TorchModel& m, int views = 0) {
  const Image grey(m.sidecar.image.width, m.sidecar.image.height, Rgb{0.5, 0.5, 0.5});
  image_pass(m, grey, false, nullptr, 0.0, {});
  if (views > 0) image_pass(m, grey, false, nullptr, 0.0, {}, draw_views(views, 0, grey.width, grey.height));
}

std::vector<std::string> axis_names(const TorchModel& m) {
  std::vector<std::string> axes;
  for (int i = 0; i < m.sidecar.output_dim; ++i) axes.push_back(m.sidecar.name + "[" + std::to_string(i) + "]");
  return axes;
}

}  // namespace

namespace {

// libtorch from Debian calls whichever BLAS libblas.so.3 is (the reference
// BLAS, or OpenBLAS / BLIS when installed: docs/plugins.md#speed); an
// optimised one keeps a thread pool of its own that torch's setting does
// not reach. Pin it to one thread too, when it is one of these.
void pin_blas_threads() {
  using SetThreads = void (*)(int);
  for (const char* name : {"openblas_set_num_threads", "bli_thread_set_num_threads"})
    if (void* f = dlsym(RTLD_DEFAULT, name)) reinterpret_cast<SetThreads>(f)(1);
}

}  // namespace

void make_torch_deterministic() {
  static std::once_flag once;
  std::call_once(once, [] {
    torch::set_num_threads(1);
    torch::set_num_interop_threads(1);
    pin_blas_threads();
    at::globalContext().setDeterministicAlgorithms(true, false);
    torch::jit::setGraphExecutorOptimize(false);
  });
}

TorchImageEncoder::TorchImageEncoder(const std::filesystem::path& model, const ImageAugmentation& augmentation)
    : model_(load_model(model, ModelKind::image_encoder)), augmentation_(augmentation) {
  if (!AugmentationLimits::views.contains(augmentation.views))
    throw std::invalid_argument("TorchImageEncoder: augmentation views outside AugmentationLimits::views");
  probe_image_model(*model_, augmentation.views);
}

std::vector<std::string> TorchImageEncoder::axes() const { return axis_names(*model_); }

std::vector<double> TorchImageEncoder::encode(const Image& image) const {
  return image_pass(*model_, image, false, nullptr, 0.0, {});
}

std::vector<double> TorchImageEncoder::encode_backward(const Image& image, const EmbeddingLossGrad& loss_grad,
                                                       double scale, std::span<double> grad_image,
                                                       GuidanceWorkspace& /*workspace*/) const {
  if (augmentation_.views == 0) return image_pass(*model_, image, false, &loss_grad, scale, grad_image);
  const auto& in = model_->sidecar.image;
  return image_pass(*model_, image, false, &loss_grad, scale, grad_image,
                    draw_views(augmentation_.views, augmentation_key(image, augmentation_), in.width, in.height));
}

int TorchImageEncoder::loss_views() const { return std::max(1, augmentation_.views); }

const ModelSidecar& TorchImageEncoder::sidecar() const { return model_->sidecar; }

TorchEmotionModel::TorchEmotionModel(const std::filesystem::path& model)
    : model_(load_model(model, ModelKind::emotion)) {
  probe_image_model(*model_);
}

namespace {
EmotionVector to_emotions(const std::vector<double>& v) {
  EmotionVector e{};
  std::copy(v.begin(), v.end(), e.begin());  // run() checked the size (9)
  return e;
}
}  // namespace

EmotionVector TorchEmotionModel::predict(const Image& image) const {
  return to_emotions(image_pass(*model_, image, true, nullptr, 0.0, {}));
}

EmotionVector TorchEmotionModel::predict_backward(const Image& image, const EmbeddingLossGrad& loss_grad, double scale,
                                                  std::span<double> grad_image,
                                                  GuidanceWorkspace& /*workspace*/) const {
  return to_emotions(image_pass(*model_, image, true, &loss_grad, scale, grad_image));
}

const ModelSidecar& TorchEmotionModel::sidecar() const { return model_->sidecar; }

TorchAudioEncoder::TorchAudioEncoder(const std::filesystem::path& model)
    : model_(load_model(model, ModelKind::audio_encoder)) {
  AudioClip silence;
  silence.samples.assign(static_cast<std::size_t>(model_->sidecar.mel.n_fft), 0.0F);
  encode(silence);
}

std::vector<std::string> TorchAudioEncoder::axes() const { return axis_names(*model_); }

std::vector<double> TorchAudioEncoder::encode(const AudioClip& clip) const {
  std::lock_guard lock(model_->mutex);
  torch::NoGradGuard no_grad;
  const MelSpec& s = model_->sidecar.mel;
  std::vector<float> mel = log_mel_spectrogram(clip, s);
  const torch::Tensor x =
      torch::from_blob(mel.data(), {1, s.n_mels, s.frames}, torch::kFloat32).to(model_->dtype).clone();
  return to_vector(run(*model_, x, "1 x input.n_mels x input.frames"));
}

const ModelSidecar& TorchAudioEncoder::sidecar() const { return model_->sidecar; }

}  // namespace sfrida::planner

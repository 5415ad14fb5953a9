// The TorchScript plug-in module (docs/plugins.md#the-plug-in-module): the
// program does not load libtorch until a model is given, then opens
// libsfrida_torch_plugin.so and plans with it. glibc's LD_DEBUG=files lists
// every shared object a process opens (on stderr), which is what is checked.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> small_plan(const fs::path& out) {
  return {"plan", "--target", source_path("assets/targets/shapes.png").string(), "--strokes", "4", "--iters", "2",
          "--width", "64", "--quiet", "--out", out.string()};
}

CliResult run_listing_loads(std::vector<std::string> args) {
  args.insert(args.begin(), {"LD_DEBUG=files", SFRIDA_EXE});
  return run_program("env", args);
}

TEST(TorchPluginCli, LibtorchIsLoadedOnlyWhenAModelIsGiven) {
  const fs::path dir = fresh_dir("torch_plugin_cli");
  CliResult r = run_listing_loads(small_plan(dir / "plain"));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err.find("libtorch_cpu"), std::string::npos) << "a plan without a model loaded libtorch";
  EXPECT_EQ(r.err.find("libsfrida_torch_plugin.so"), std::string::npos);

  std::vector<std::string> with_model = small_plan(dir / "model");
  with_model.insert(with_model.end(), {"--emotion", "awe", "--emotion-model", SFRIDA_TORCH_MODELS "/emotion.pt"});
  r = run_listing_loads(with_model);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("libsfrida_torch_plugin.so"), std::string::npos);
  EXPECT_NE(r.err.find("libtorch_cpu"), std::string::npos);
  EXPECT_TRUE(fs::is_regular_file(dir / "model" / "plan.json"));
}

TEST(TorchPluginCli, AnErrorInsideTheModuleIsOneMessageAndExitTwo) {
  const fs::path out = fresh_dir("torch_plugin_bad") / "run";
  std::vector<std::string> args = small_plan(out);
  // The sidecar says image_encoder: the module's loader refuses it, and the
  // exception crosses back into the program, which reports it.
  args.insert(args.end(), {"--emotion", "awe", "--emotion-model", SFRIDA_TORCH_MODELS "/corrupt.pt"});
  const CliResult r = run_sfrida(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("corrupt.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "a refused model left a run folder";
}

}  // namespace
}  // namespace sfrida::test

// `cmake --install` (docs/cli.md#install): the program, models/ and assets/
// under a fresh prefix; the installed program plans, and finds its models
// in PREFIX/share/sfrida/models (not in the source tree it was built from).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

/// This build, `cmake --install`ed into a fresh prefix.
struct Installed {
  fs::path prefix, exe, share;
};

Installed install_fresh(const std::string& name) {
  const fs::path prefix = fresh_dir(name);
  const CliResult install = run_program(SFRIDA_CMAKE, {"--install", SFRIDA_BUILD_DIR, "--prefix", prefix.string()});
  EXPECT_EQ(install.status, 0) << install.out << install.err;
  return {prefix, prefix / "bin" / "sfrida", prefix / "share" / "sfrida"};
}

TEST(InstallCli, TheInstalledProgramPlansAndReadsItsInstalledModels) {
  const auto [prefix, exe, share] = install_fresh("install_prefix");
  ASSERT_TRUE(fs::is_regular_file(exe));
  ASSERT_TRUE(fs::is_regular_file(share / "models" / "xarm7.urdf"));
  ASSERT_TRUE(fs::is_regular_file(share / "assets" / "targets" / "shapes.png"));

  const fs::path run = fresh_dir("install_run") / "plan";
  CliResult r = run_program(exe.string(), {"plan", "--target", (share / "assets" / "targets" / "shapes.png").string(),
                                           "--strokes", "4", "--iters", "2", "--width", "64", "--quiet", "--out",
                                           run.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  ASSERT_TRUE(fs::is_regular_file(run / "plan.json"));
  r = run_program(exe.string(), {"kin", "reach", "--plan", (run / "plan.json").string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).value("strokes", -1), 4) << r.out;

  // Break the installed scene: the installed program must name it (it read
  // PREFIX/share/sfrida/models, not the source tree's models/).
  write_text(share / "models" / "scene.json", "{ not json");
  r = run_program(exe.string(), {"kin", "reach", "--plan", (run / "plan.json").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find((share / "models" / "scene.json").string()), std::string::npos) << r.err;
}

#ifdef SFRIDA_TORCH_MODELS
// The installed program opens the installed plug-in module, PREFIX/lib/sfrida/
// (glibc's LD_DEBUG=files names each object a process opens).
TEST(InstallCli, TheInstalledProgramOpensTheInstalledPluginModule) {
  const auto [prefix, exe, share] = install_fresh("install_plugin_prefix");
  ASSERT_TRUE(fs::is_regular_file(exe));
  const fs::path run = fresh_dir("install_plugin_run") / "plan";
  const CliResult r = run_program(
      "env", {"LD_DEBUG=files", exe.string(), "plan", "--target", (share / "assets" / "targets" / "shapes.png").string(),
              "--emotion", "awe", "--emotion-model", SFRIDA_TORCH_MODELS "/emotion.pt", "--strokes", "4", "--iters",
              "2", "--width", "64", "--quiet", "--out", run.string()});
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string installed = (fs::canonical(prefix) / "lib" / "sfrida" / "libsfrida_torch_plugin.so").string();
  EXPECT_NE(r.err.find("file=" + installed), std::string::npos) << "expected " << installed << " to be opened";
  EXPECT_TRUE(fs::is_regular_file(run / "plan.json"));
}
#endif

}  // namespace
}  // namespace sfrida::test

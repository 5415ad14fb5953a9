// The CMake package (docs/architecture.md#using-sfrida-from-cmake): `cmake
// --install` into a fresh prefix, then a project outside sfrida
// (tests/package/consumer/) finds it with find_package(sfrida 0.1 REQUIRED),
// builds against the installed libraries and headers, plans, renders and
// paints on the twin from the installed models; requests the package cannot
// meet (tests/package/request/) fail the configure saying why; and the torch
// component (tests/package/torch_consumer/) is there exactly when built.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {
namespace {

namespace fs = std::filesystem;

/// One installed prefix for the suite (installing is the slow, shared part).
const fs::path& installed_prefix() {
  static const fs::path prefix = [] {
    const fs::path p = fresh_dir("package_prefix");
    const CliResult install = run_program(SFRIDA_CMAKE, {"--install", SFRIDA_BUILD_DIR, "--prefix", p.string()});
    EXPECT_EQ(install.status, 0) << install.out << install.err;
    return p;
  }();
  return prefix;
}

/// Configures `project` (a folder under tests/package/) into a fresh build
/// folder against the installed prefix, with the build's own generator and
/// compiler (and no build type: the consumer's own code needs no optimising).
CliResult configure(const std::string& project, const fs::path& build, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = {"-S", source_path("tests/package/" + project).string(), "-B", build.string(),
                                   "-G", SFRIDA_CMAKE_GENERATOR,
                                   "-DCMAKE_CXX_COMPILER=" SFRIDA_CXX_COMPILER,
                                   "-DCMAKE_PREFIX_PATH=" + installed_prefix().string()};
  if (std::string(SFRIDA_CXX_COMPILER_LAUNCHER) != "")
    args.push_back("-DCMAKE_CXX_COMPILER_LAUNCHER=" SFRIDA_CXX_COMPILER_LAUNCHER);
  for (auto& a : extra) args.push_back(std::move(a));
  return run_program(SFRIDA_CMAKE, args);
}

TEST(Package, InstallsTheLibrariesHeadersAndConfigFiles) {
  const fs::path& prefix = installed_prefix();
  const fs::path cmake_dir = prefix / SFRIDA_INSTALL_LIBDIR / "cmake" / "sfrida";
  EXPECT_TRUE(fs::is_regular_file(cmake_dir / "sfridaConfig.cmake"));
  EXPECT_TRUE(fs::is_regular_file(cmake_dir / "sfridaConfigVersion.cmake"));
  EXPECT_TRUE(fs::is_regular_file(cmake_dir / "sfridaTargets.cmake"));
  EXPECT_TRUE(fs::is_regular_file(cmake_dir / "SfridaLinkDependencies.cmake"));
  for (const char* stage : {"core", "stroke", "objective", "guidance", "optimize", "otg", "robot", "motion", "render",
                            "capture", "twin", "calibration", "report"})
    EXPECT_TRUE(fs::is_regular_file(prefix / SFRIDA_INSTALL_LIBDIR / ("libsfrida_" + std::string(stage) + ".a")))
        << stage;
  EXPECT_TRUE(fs::is_regular_file(prefix / "include" / "sfrida" / "twin" / "twin.hpp"));
  EXPECT_TRUE(fs::is_regular_file(prefix / "include" / "sfrida" / "core" / "error.hpp"));
  EXPECT_EQ(fs::is_regular_file(cmake_dir / "sfridaTorchTargets.cmake"), SFRIDA_WITH_TORCH_BUILT != 0);
  // The build's own warning flags are not part of the package.
  const std::string targets = slurp(cmake_dir / "sfridaTargets.cmake");
  EXPECT_EQ(targets.find("sfrida_warnings"), std::string::npos);
  EXPECT_EQ(targets.find("-Werror"), std::string::npos);
  EXPECT_EQ(targets.find(SFRIDA_SOURCE_DIR), std::string::npos) << "the exported targets name the source tree";
}

TEST(Package, AConsumerProjectBuildsAgainstTheInstalledPackageAndPaints) {
  const fs::path& prefix = installed_prefix();
  const fs::path build = fresh_dir("package_consumer");
  const CliResult configured = configure("consumer", build);
  ASSERT_EQ(configured.status, 0) << configured.out << configured.err;
  const CliResult built = run_program(SFRIDA_CMAKE, {"--build", build.string(), "-j", "2"});
  ASSERT_EQ(built.status, 0) << built.out << built.err;

  const fs::path exe = build / "sfrida_consumer";
  const fs::path share = prefix / "share" / "sfrida";
  const CliResult r = run_program(exe.string(), {(share / "assets" / "targets" / "shapes.png").string(), "1"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out.at("sfrida_version"), SFRIDA_VERSION_STRING);
  EXPECT_EQ(fs::path(out.at("models_dir").get<std::string>()).lexically_normal(), (share / "models").lexically_normal());
  EXPECT_GT(out.at("installed_headers").get<int>(), 60) << "the headers of every stage";

  const nlohmann::json& plan = out.at("plan");
  EXPECT_EQ(plan.at("strokes"), 6);
  // The optimizer made progress towards the target: measured 0.1353 -> 0.1282
  // (ratio 0.948; six strokes on a 64 px raster can do only so much).
  EXPECT_LT(plan.at("loss_last").get<double>(), 0.97 * plan.at("loss_first").get<double>()) << plan;
  // The stroke renderer draws the plan exactly as the optimizer's last pass did.
  EXPECT_EQ(plan.at("rerender_max_difference").get<double>(), 0.0) << plan;

  const nlohmann::json& twin = out.at("twin");
  EXPECT_EQ(twin.at("status"), "ok") << twin;
  EXPECT_EQ(twin.at("strokes"), 1);
  EXPECT_EQ(twin.at("stroke_records"), 1);
  EXPECT_GT(twin.at("canvas_contacts").get<long>(), 0) << twin;
  // One stroke of at most 10 cm x 9 mm on the 25.4 x 20.3 cm canvas: measured
  // 10890 painted texels of 826008 (1.3 %); a stroke covers at most 1.7 %.
  EXPECT_GT(twin.at("painted_texels").get<long>(), 5000) << twin;
  EXPECT_LT(twin.at("painted_texels").get<long>(), twin.at("texels").get<long>() / 20) << twin;
  EXPECT_LT(twin.at("max_tracking_error_rad").get<double>(), 0.01) << twin;

  // It reads the installed models: a broken installed stroke model is the file it names.
  const fs::path brush_model = share / "models" / "brush_model.json";
  write_text(brush_model, "{ not json");
  const CliResult broken = run_program(exe.string(), {(share / "assets" / "targets" / "shapes.png").string(), "1"});
  EXPECT_EQ(broken.status, 2) << broken.err;
  EXPECT_NE(broken.err.find(brush_model.string()), std::string::npos) << broken.err;
}

TEST(Package, ARequestTheInstalledPackageCannotMeetFailsTheConfigure) {
  const std::string version = SFRIDA_VERSION_STRING;
  // A newer version, and the next minor one (0.x: a minor version may change the interfaces).
  for (const std::string request : {"99", "0.2"}) {
    const CliResult r = configure("request", fresh_dir("package_request_" + request), {"-DREQUEST_VERSION=" + request});
    EXPECT_NE(r.status, 0) << request << "\n" << r.out;
    EXPECT_NE(r.err.find("requested version \"" + request + "\""), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("version: " + version), std::string::npos) << r.err;
  }
  const CliResult unknown = configure("request", fresh_dir("package_request_unknown"), {"-DREQUEST_COMPONENTS=viewer"});
  EXPECT_NE(unknown.status, 0) << unknown.out;
  EXPECT_NE(unknown.err.find("it has no component 'viewer'"), std::string::npos) << unknown.err;

  // A package the libraries link is missing on the consumer's machine (here
  // pkg-config finds no module at all): the message names the first one.
  const char* had = std::getenv("PKG_CONFIG_LIBDIR");
  const std::optional<std::string> previous = had ? std::optional<std::string>(had) : std::nullopt;
  ::setenv("PKG_CONFIG_LIBDIR", "/nonexistent", 1);
  const CliResult missing = configure("request", fresh_dir("package_request_missing"));
  if (previous)
    ::setenv("PKG_CONFIG_LIBDIR", previous->c_str(), 1);
  else
    ::unsetenv("PKG_CONFIG_LIBDIR");
  EXPECT_NE(missing.status, 0) << missing.out;
  EXPECT_NE(missing.err.find("pkg-config module sndfile"), std::string::npos) << missing.err;
}

// The optional part: from a build without the plug-ins, COMPONENTS torch is
// refused saying so; from one with them, it gives sfrida::torch, and a
// program on it reaches libtorch's loader (a file that is no TorchScript
// archive is refused by libtorch, and the plug-in names it).
TEST(Package, TheTorchComponentGivesThePlugInsExactlyWhenTheyWereBuilt) {
  if (SFRIDA_WITH_TORCH_BUILT == 0) {
    const CliResult torch = configure("request", fresh_dir("package_request_torch"), {"-DREQUEST_COMPONENTS=torch"});
    EXPECT_NE(torch.status, 0) << torch.out;
    EXPECT_NE(torch.err.find("built without the TorchScript plug-ins"), std::string::npos) << torch.err;
    return;
  }
  const fs::path build = fresh_dir("package_torch_consumer");
  const CliResult configured = configure("torch_consumer", build);
  ASSERT_EQ(configured.status, 0) << configured.out << configured.err;
  const CliResult built = run_program(SFRIDA_CMAKE, {"--build", build.string()});
  ASSERT_EQ(built.status, 0) << built.out << built.err;

  const fs::path models = fresh_dir("package_torch_model");
  write_text(models / "encoder.pt", "not a TorchScript archive");
  write_text(models / "encoder.json",
             R"({"format": "sfrida.model", "version": 1, "kind": "image_encoder", "name": "not-a-model",
                 "input": {"width": 8, "height": 8, "mean": [0.5, 0.5, 0.5], "std": [0.25, 0.25, 0.25]},
                 "output_dim": 4})");
  const CliResult r = run_program((build / "sfrida_torch_consumer").string(), {(models / "encoder.pt").string()});
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.out.find("libtorch set up"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find((models / "encoder.pt").string() + ": not a loadable TorchScript model"), std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace sfrida::test

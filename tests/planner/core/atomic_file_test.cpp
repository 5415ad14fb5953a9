// write_file_atomic and the removal of stale temporaries (docs/reliability.md#atomic-writes).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sfrida/core/atomic_file.hpp"
#include "sfrida/core/content_hash.hpp"
#include "sfrida/core/error.hpp"

namespace sfrida {
namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("sfrida_atomic_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

void touch(const fs::path& p) { std::ofstream(p) << "x"; }

pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(AtomicFile, WritesTheBytesAndLeavesNoTemporary) {
  const fs::path dir = fresh("write");
  const std::string bytes(100000, 'a');
  write_file_atomic(dir / "f.bin", bytes);
  EXPECT_EQ(read_file(dir / "f.bin"), bytes);
  write_file_atomic(dir / "f.bin", "short");
  EXPECT_EQ(read_file(dir / "f.bin"), "short");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  EXPECT_THROW(write_file_atomic(dir / "missing" / "f.bin", "x"), InputError);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, AppendsToTheEndOfAnExistingFileOnly) {
  const fs::path dir = fresh("append");
  write_file_atomic(dir / "rows.csv", "1,2\n");
  append_file_durably(dir / "rows.csv", "3,4\n");
  append_file_durably(dir / "rows.csv", "");
  append_file_durably(dir / "rows.csv", "5,6\n");
  EXPECT_EQ(read_file(dir / "rows.csv"), "1,2\n3,4\n5,6\n");
  try {
    append_file_durably(dir / "missing.csv", "x");
    ADD_FAILURE() << "appended to a file that does not exist";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "missing.csv"));
}

TEST(AtomicFile, RemovesOnlyTheTemporariesOfDeadProcesses) {
  const fs::path dir = fresh("stale");
  const pid_t dead = dead_pid();
  const fs::path stale = dir / ("a.png.tmp-" + std::to_string(dead));
  const fs::path stale_video = dir / ("video.mp4.tmp-" + std::to_string(dead) + ".mp4");
  const fs::path ours = dir / ("b.png.tmp-" + std::to_string(::getpid()));
  const fs::path live = dir / "c.png.tmp-1";  // init is alive
  const fs::path not_ours = dir / "d.tmp-12abc";
  const fs::path plain = dir / "e.png";
  for (const auto& p : {stale, stale_video, ours, live, not_ours, plain}) touch(p);
  EXPECT_EQ(remove_stale_temporaries(dir), 2);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_FALSE(fs::exists(stale_video));
  for (const auto& p : {ours, live, not_ours, plain}) EXPECT_TRUE(fs::exists(p)) << p;
  // ensure_output_dir does it too.
  touch(stale);
  ensure_output_dir(dir);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_EQ(remove_stale_temporaries(dir / "no_such_folder"), 0);
}

// A writer killed with its parent may be left a zombie nobody reaps (a
// container's PID 1 that does not wait): kill(pid, 0) still finds it, yet it
// writes nothing more, so its temporaries are stale.
TEST(AtomicFile, RemovesTheTemporariesOfAZombie) {
  const fs::path dir = fresh("zombie");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) ::_exit(0);
  // Not reaped yet: wait until it has exited (WNOWAIT leaves it a zombie).
  siginfo_t info{};
  ASSERT_EQ(::waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOWAIT), 0);
  ASSERT_EQ(::kill(child, 0), 0) << "the zombie should still be found by kill(pid, 0)";
  const fs::path stale = dir / ("photo_00.png.tmp-" + std::to_string(child));
  touch(stale);
  const int removed = remove_stale_temporaries(dir);
  int status = 0;
  ::waitpid(child, &status, 0);
  EXPECT_EQ(removed, 1);
  EXPECT_FALSE(fs::exists(stale));
}

TEST(ContentHash, IsFnv1aAndTellsInputsApart) {
  // FNV-1a 64 of "" is its offset basis; of "a" a published test vector.
  EXPECT_EQ(content_hash(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(content_hash("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(content_hash_hex("a"), "af63dc4c8601ec8c");
  EXPECT_NE(content_hash("plan 1"), content_hash("plan 2"));
}

}  // namespace
}  // namespace sfrida

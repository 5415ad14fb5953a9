// The CLI's contract: bad input ends with one clear message and exit status 2.
#include <gtest/gtest.h>

#include "apps/cli_test_util.hpp"

namespace sfrida::test {

TEST(Cli, VersionPrintsTheVersion) {
  const auto r = run_sfrida({"--version"});
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("sfrida " SFRIDA_VERSION_STRING), std::string::npos) << r.out;
}

TEST(Cli, UnknownSubcommandIsExit2) {
  const auto r = run_sfrida({"paint-a-masterpiece"});
  EXPECT_EQ(r.status, 2);
  EXPECT_FALSE(r.err.empty());
}

TEST(Cli, UnknownOptionIsExit2) {
  const auto r = run_sfrida({"render", "--plan", "p.json", "--out", "o.png", "--no-such-option"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no-such-option"), std::string::npos) << r.err;
}

}  // namespace sfrida::test

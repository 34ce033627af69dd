// slat-colortable and slat-perception-debug: usage errors exit 2 with a
// message naming the option; other failures exit 1.
#include "slat/testing/child_process.hpp"

#include <gtest/gtest.h>

namespace {

using slat::test::run_program;

/// The tool with the source tree's config (tests run in the build tree).
std::vector<std::string> tool(const std::string& name, std::vector<std::string> args) {
  std::vector<std::string> argv{slat::test::program(name), "--config-dir", std::string(SLAT_SOURCE_DIR) + "/config"};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

TEST(PerceptionTools, BadOptionsExitTwoWithAMessage) {
  struct Case {
    std::vector<std::string> argv;
    std::string mentions;
  };
  const std::vector<Case> cases{
      {tool("slat-colortable", {"--bogus"}), "--bogus"},
      {tool("slat-colortable", {"--real", "7"}), "--real"},
      {tool("slat-colortable", {}), "no images"},
      {tool("slat-perception-debug", {"--camera", "middle"}), "--camera"},
      {tool("slat-perception-debug", {"--real", "0"}), "--real"},
      {tool("slat-perception-debug", {"--pose", "1,x,3"}), "--pose"},
      {tool("slat-perception-debug", {"--frame", "many"}), "--frame"},
  };
  for (const Case& c : cases) {
    const auto r = run_program(c.argv);
    EXPECT_EQ(r.status, 2) << c.argv.back() << ": " << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << r.err;
  }
}

TEST(PerceptionTools, HelpExitsZeroAndAMissingImageOne) {
  EXPECT_EQ(run_program(tool("slat-colortable", {"--help"})).status, 0);
  const auto r = run_program(tool("slat-perception-debug", {"--image", "/nonexistent/frame.png", "-o", "/tmp"}));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/frame.png"), std::string::npos) << r.err;
}

}  // namespace

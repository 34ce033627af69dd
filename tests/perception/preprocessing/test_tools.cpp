// slat-colortable and slat-perception-debug: usage errors exit 2 with a
// message naming the option; other failures exit 1.
#include "slat/testing/child_process.hpp"

#include <gtest/gtest.h>

namespace {

using slat::test::program;
using slat::test::run_program;

TEST(PerceptionTools, BadOptionsExitTwoWithAMessage) {
  struct Case {
    std::vector<std::string> argv;
    std::string mentions;
  };
  const std::vector<Case> cases{
      {{program("slat-colortable"), "--bogus"}, "--bogus"},
      {{program("slat-colortable"), "--real", "7"}, "--real"},
      {{program("slat-colortable")}, "no images"},
      {{program("slat-perception-debug"), "--camera", "middle"}, "--camera"},
      {{program("slat-perception-debug"), "--real", "0"}, "--real"},
      {{program("slat-perception-debug"), "--pose", "1,x,3"}, "--pose"},
      {{program("slat-perception-debug"), "--frame", "many"}, "--frame"},
  };
  for (const Case& c : cases) {
    const auto r = run_program(c.argv);
    EXPECT_EQ(r.status, 2) << c.argv.back() << ": " << r.err;
    EXPECT_NE(r.err.find(c.mentions), std::string::npos) << r.err;
  }
}

TEST(PerceptionTools, HelpExitsZeroAndAMissingImageOne) {
  EXPECT_EQ(run_program({program("slat-colortable"), "--help"}).status, 0);
  const auto r = run_program({program("slat-perception-debug"), "--image", "/nonexistent/frame.png", "-o", "/tmp"});
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("/nonexistent/frame.png"), std::string::npos) << r.err;
}

}  // namespace

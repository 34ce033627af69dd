// slat-motion on LoLA, driven by the LoLA emulator (a real process speaking
// LoLA's msgpack at 83 Hz on a socket of the test's own): a walk request
// becomes joint commands within the limits, malformed packets are counted,
// LoLA's silence is reported, and a stale behavior makes motion stand.
#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "slat/behavior/board.hpp"
#include "slat/core/time.hpp"
#include "slat/motion/board.hpp"
#include "slat/motion/joints.hpp"
#include "slat/shm/board.hpp"
#include "slat/testing/child_process.hpp"
#include "slat/testing/unique_ns.hpp"
#include "slat/testing/wait.hpp"

using namespace slat;
namespace fs = std::filesystem;
using test::program;
using test::wait_until;

namespace {

const std::string kConfig = std::string(SLAT_SOURCE_DIR) + "/config";

/// The emulator, slat-motion on it (or through slat-lola-bridge), and this test as behavior.
class LolaRig {
 public:
  enum class Bridge { in_motion, own_process };
  explicit LolaRig(std::vector<std::string> emulator_args, std::vector<std::string> motion_args = {},
                   Bridge bridge = Bridge::in_motion) {
    dir_ = fs::temp_directory_path() / ("slat-lola-" + ns_.name());
    fs::create_directories(dir_);
    socket_ = (dir_ / "robocup").string();
    record_ = dir_ / "actuators.jsonl";
    std::vector<std::string> argv{program("slat-lola-emulator"), "--socket", socket_, "--record",
                                  record_.string()};
    argv.insert(argv.end(), emulator_args.begin(), emulator_args.end());
    emulator_.emplace(argv);
    wait_until([&] { return fs::exists(socket_); }, 10);
    std::vector<std::string> motion{program("slat-motion"), "--ns", ns_.name(), "--config-dir", kConfig,
                                    "--log-level", "warn"};
    if (bridge == Bridge::own_process) {
      bridge_.emplace(std::vector<std::string>{program("slat-lola-bridge"), "--lola", socket_, "--ns", ns_.name(),
                                               "--config-dir", kConfig, "--log-level", "warn"});
      motion.emplace_back("--lola-bridge");
    } else {
      motion.insert(motion.end(), {"--lola", socket_});
    }
    motion.insert(motion.end(), motion_args.begin(), motion_args.end());
    motion_.emplace(motion);
  }
  ~LolaRig() {
    behavior_process_.reset();
    motion_.reset();
    bridge_.reset();
    emulator_.reset();
    fs::remove_all(dir_);
  }

  /// Behavior's board, written by the test (the process test's own pid is alive).
  void request(const motion::MotionRequest& r) {
    if (!behavior_) behavior_.emplace(ns_.board("behavior"));
    behavior_->write<"request">(r, core::monotonic_ns());
  }

  std::optional<motion::MotionStatus> status() { return latest<"status">(); }
  std::optional<motion::MotionState> state() { return latest<"state">(); }

  /// The emulator's record so far. It is still writing: a last line without
  /// its newline is not complete yet, and is left for the next read.
  std::vector<nlohmann::json> recorded() const {
    std::vector<nlohmann::json> lines;
    std::ifstream in(record_);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t begin = 0;
    for (std::size_t end = text.find('\n'); end != std::string::npos; end = text.find('\n', begin)) {
      if (end > begin) lines.push_back(nlohmann::json::parse(text.substr(begin, end - begin)));
      begin = end + 1;
    }
    return lines;
  }
  bool motion_running() { return motion_->running(); }
  void kill_motion() {
    motion_->kill(SIGKILL);
    motion_->wait();
  }

  /// The real slat-behavior instead of the test: it plays the game (no
  /// GameController, no perception): player 1 keeps goal, so it walks there.
  test::ChildProcess& start_behavior() {
    behavior_process_.emplace(std::vector<std::string>{program("slat-behavior"), "--ns", ns_.name(),
                                                       "--config-dir", kConfig, "--log-level", "warn"});
    return *behavior_process_;
  }

 private:
  template <shm::Name Entry>
  auto latest() -> std::optional<typename motion::Board::Entry<Entry>::Type> {
    const auto v = motion_board_.read<Entry>();
    if (!v) return std::nullopt;
    return v->value;
  }

  test::ScopedNamespace ns_;
  fs::path dir_;
  std::string socket_;
  fs::path record_;
  std::optional<test::ChildProcess> emulator_;
  std::optional<test::ChildProcess> motion_;
  std::optional<test::ChildProcess> behavior_process_;
  std::optional<test::ChildProcess> bridge_;
  std::optional<shm::Writer<behavior::Board>> behavior_;
  shm::Reader<motion::Board> motion_board_{ns_.board("motion")};
};

motion::MotionRequest walk_forward() {
  motion::MotionRequest r;
  r.mode = motion::MotionMode::walk;
  r.vx_mm_s = 200;
  return r;
}

}  // namespace

TEST(LolaMotion, AWalkRequestBecomesJointCommandsWithinTheLimits) {
  LolaRig rig({});
  ASSERT_TRUE(wait_until([&] {
    rig.request(walk_forward());
    const auto s = rig.status();
    return s && s->lola_connected && s->steps >= 6;
  }, 30)) << "motion did not walk on LoLA";
  const auto state = rig.state();
  ASSERT_TRUE(state);
  EXPECT_GT(state->sample.odometry.x(), 50.0);
  const auto lines = rig.recorded();
  ASSERT_GT(lines.size(), 50u);
  double knee_lo = 10, knee_hi = -10;
  for (const auto& l : lines) {
    ASSERT_EQ(l["position"].size(), motion::kJointCount);
    for (std::size_t i = 0; i < motion::kJointCount; ++i) {
      const double v = l["position"][i].get<double>();
      ASSERT_TRUE(motion::kNaoV6Limits[i].contains(v)) << motion::kJointNames[i] << " = " << v;
    }
    const double knee = l["position"][motion::index(motion::Joint::LKneePitch)].get<double>();
    if (l["stiffness"][motion::index(motion::Joint::LKneePitch)].get<double>() > 0) {
      knee_lo = std::min(knee_lo, knee);
      knee_hi = std::max(knee_hi, knee);
    }
  }
  EXPECT_GT(knee_hi - knee_lo, 0.05) << "the legs step";
}

TEST(LolaMotion, MalformedAndReorderedPacketsAreCountedAndSurvived) {
  LolaRig rig({"--malformed-every", "5", "--reorder"});
  ASSERT_TRUE(wait_until([&] {
    const auto s = rig.status();
    return s && s->lola_malformed >= 8 && s->lola_packets >= 30;
  }, 30));
  EXPECT_TRUE(rig.motion_running());
  const auto s = rig.status();
  // Four in five packets are good (in reversed key order), one is refused.
  EXPECT_GT(s->lola_packets, 2 * s->lola_malformed);
}

TEST(LolaMotion, LolaFallingSilentIsReported) {
  LolaRig rig({"--stop-after", "1.0"});
  ASSERT_TRUE(wait_until([&] {
    const auto s = rig.status();
    return s && s->lola_packets > 20;
  }, 30));
  ASSERT_TRUE(wait_until([&] {
    const auto s = rig.status();
    return s && s->lola_silent == 1;
  }, 30)) << "the board does not say LoLA went silent";
  EXPECT_TRUE(rig.motion_running());
}

TEST(LolaMotion, StaleBehaviorMakesMotionStand) {
  LolaRig rig({});
  ASSERT_TRUE(wait_until([&] {
    rig.request(walk_forward());
    const auto s = rig.state();
    return s && s->walking && !s->behavior_stale;
  }, 30));
  // Behavior stops writing: its request grows old.
  ASSERT_TRUE(wait_until([&] {
    const auto s = rig.state();
    return s && s->behavior_stale && !s->walking;
  }, 30)) << "motion kept walking on a stale request";
}

namespace {

/// Whether the emulator's last recorded command has the robot sitting and limp.
bool sitting_and_limp(const std::vector<nlohmann::json>& lines) {
  if (lines.size() < 100) return false;
  const auto& last = lines.back();
  for (std::size_t i = 0; i < motion::kJointCount; ++i) {
    if (last["stiffness"][i].get<double>() != 0.0) return false;
  }
  return last["position"][motion::index(motion::Joint::LKneePitch)].get<double>() > 2.0;
}

}  // namespace

TEST(LolaMotion, ThroughTheBridgeProcessAWalkRequestBecomesJointCommands) {
  LolaRig rig({}, {}, LolaRig::Bridge::own_process);
  ASSERT_TRUE(wait_until([&] {
    rig.request(walk_forward());
    const auto s = rig.state();
    const auto st = rig.status();
    return s && s->walking && st && st->lola_connected && st->lola_packets > 50;
  }, 30)) << "motion did not walk on LoLA through slat-lola-bridge";
  const auto knee = motion::index(motion::Joint::LKneePitch);
  bool stiff = false;
  for (const auto& l : rig.recorded()) stiff |= l["stiffness"][knee].get<double>() > 0.5;
  EXPECT_TRUE(stiff) << "LoLA never got motion's stiff joints";
}

// NaoTH's "the core is dead": motion is killed, the bridge process sits the
// robot down and takes the stiffness away.
TEST(LolaMotion, WhenMotionDiesTheBridgeProcessSitsTheRobotDownAndGoesLimp) {
  LolaRig rig({}, {}, LolaRig::Bridge::own_process);
  ASSERT_TRUE(wait_until([&] {
    rig.request(walk_forward());
    const auto s = rig.state();
    return s && s->walking;
  }, 30));
  EXPECT_FALSE(sitting_and_limp(rig.recorded()));
  rig.kill_motion();
  EXPECT_TRUE(wait_until([&] { return sitting_and_limp(rig.recorded()); }, 30))
      << "the robot was not left sitting and limp after motion died";
}

TEST(LolaMotion, KilledBehaviorProcessMakesMotionStand) {
  LolaRig rig({});
  auto& behavior = rig.start_behavior();
  ASSERT_TRUE(wait_until([&] {
    const auto s = rig.state();
    return s && s->walking && !s->behavior_stale;
  }, 30)) << "the game behavior did not make motion walk";
  behavior.kill(SIGKILL);
  behavior.wait();
  ASSERT_TRUE(wait_until([&] {
    const auto s = rig.state();
    return s && s->behavior_stale && !s->walking;
  }, 30)) << "motion kept walking after behavior died";
  EXPECT_TRUE(rig.motion_running());
}

TEST(LolaMotion, WhenTheCycleHangsTheBridgeSitsTheRobotDownAndGoesLimp) {
  LolaRig rig({}, {"--debug-stall-after", "2"});
  const auto knee = motion::index(motion::Joint::LKneePitch);
  ASSERT_TRUE(wait_until([&] { return sitting_and_limp(rig.recorded()); }, 30))
      << "the robot was not left sitting and limp";
  // Before the hang it stood with stiffness.
  const auto lines = rig.recorded();
  bool stood = false;
  for (const auto& l : lines) stood |= l["stiffness"][knee].get<double>() > 0.5;
  EXPECT_TRUE(stood);
  EXPECT_TRUE(rig.motion_running());  // the process is alive, its cycle is not
}

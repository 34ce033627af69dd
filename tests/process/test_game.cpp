// A game scene (issue 8): the whole team in lockstep on game-kickoff.yaml,
// whose sim GameController sends INITIAL, READY, SET and PLAYING and
// penalises player 3. Judged from the run folder: the sim's truth and what
// each robot's behavior said it did (behavior/robot_T_P.jsonl).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "slat/behavior/game_behavior.hpp"
#include "slat/core/field.hpp"
#include "slat/eval/trajectory.hpp"
#include "slat/testing/source_tree.hpp"
#include "slat/testing/unique_ns.hpp"
#include "team_run.hpp"

using namespace slat;
namespace fs = std::filesystem;

namespace {


// The scenario's GameController timeline (config/scenarios/game-kickoff.yaml).
constexpr double kReadyEnds_s = 19, kPlayingStarts_s = 21;
constexpr double kPenaltyStarts_s = 27, kPenaltyEnds_s = 33, kPenaltyTeleport_s = 28.5;

struct BehaviorLine {
  double t = 0;
  std::string game, role, state;
};

std::vector<BehaviorLine> read_behavior(const fs::path& file) {
  std::vector<BehaviorLine> lines;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    lines.push_back({j["t"].get<double>(), j["game"], j["role"], j["state"]});
  }
  return lines;
}

/// The latest line at or before t.
const BehaviorLine* at(const std::vector<BehaviorLine>& lines, double t) {
  const BehaviorLine* last = nullptr;
  for (const auto& l : lines) {
    if (l.t > t) break;
    last = &l;
  }
  return last;
}

/// The pose at t, interpolated (the sim writes one every 10 ms).
eval::StampedPose truth_at(const eval::Trajectory& tr, double t) { return eval::pose_at(tr, t).value(); }

double distance(const eval::StampedPose& a, double x, double y) { return std::hypot(a.x_mm - x, a.y_mm - y); }

}  // namespace

TEST(Game, ReadySetPlayingKickAndPenaltyAsTheGameControllerSays) {
  test::ScopedNamespace ns;
  const auto out = test::fresh_dir("game");
  const auto team = test::run_program(test::team_args("game-kickoff.yaml", ns.name(), out, {"--lockstep", "--duration", "35"}));
  ASSERT_EQ(team.status, 0) << team.err;

  const auto field = core::FieldModel::load(test::config_dir());
  const auto params = behavior::load_game_params(test::config_dir(), field.dimensions());
  const behavior::GameBehavior game(field.dimensions(), params);
  std::map<int, eval::Trajectory> truth;
  std::map<int, std::vector<BehaviorLine>> said;
  for (int player = 1; player <= 3; ++player) {
    const std::string id = "robot_1_" + std::to_string(player);
    truth[player] = eval::read_tum(out / "truth" / (id + ".tum"));
    said[player] = read_behavior(out / "behavior" / (id + ".jsonl"));
    ASSERT_FALSE(said[player].empty()) << id;
  }
  const auto ball = eval::read_tum(out / "truth" / "ball.tum");

  // READY: everyone walked from the sideline to its kick-off position, and
  // says so; SET: nobody moves.
  for (int player = 1; player <= 3; ++player) {
    SCOPED_TRACE("player " + std::to_string(player));
    const auto ready = game.ready_pose(player, true);
    const auto end_of_ready = truth_at(truth[player], kReadyEnds_s);
    EXPECT_LT(distance(end_of_ready, ready.x(), ready.y()), 250.0);
    EXPECT_GT(distance(truth_at(truth[player], 0.5), ready.x(), ready.y()), 1000.0);  // it did walk
    EXPECT_EQ(at(said[player], kReadyEnds_s - 0.5)->game, "ready");
    const auto start_of_set = truth_at(truth[player], kReadyEnds_s + 0.3);
    EXPECT_LT(distance(truth_at(truth[player], kPlayingStarts_s - 0.05), start_of_set.x_mm, start_of_set.y_mm), 30.0);
    EXPECT_EQ(at(said[player], kPlayingStarts_s - 0.1)->game, "set");
  }

  // PLAYING: player 1 keeps goal; of the field players exactly one is the
  // striker at almost every moment, in the robots' own words.
  int samples = 0, one_striker = 0;
  for (double t = kPlayingStarts_s + 0.5; t < kPenaltyStarts_s; t += 0.1) {
    ++samples;
    EXPECT_EQ(at(said[1], t)->role, "keeper") << "t " << t;
    const int strikers = (at(said[2], t)->role == "striker") + (at(said[3], t)->role == "striker");
    one_striker += strikers == 1;
  }
  EXPECT_GE(one_striker, 0.9 * samples) << one_striker << " of " << samples;

  // The striker reached the ball and kicked it towards the opponent goal.
  double kick_t = -1;
  for (std::size_t i = 1; i < ball.size(); ++i) {
    const double speed = std::hypot(ball[i].x_mm - ball[i - 1].x_mm, ball[i].y_mm - ball[i - 1].y_mm) /
                         (ball[i].t_s - ball[i - 1].t_s);
    if (speed > 500) {
      kick_t = ball[i].t_s;
      break;
    }
  }
  ASSERT_GT(kick_t, kPlayingStarts_s) << "the ball was never kicked";
  const auto ball_at_kick = truth_at(ball, kick_t - 0.05);
  int kicker = 0;
  for (int player = 2; player <= 3; ++player) {
    if (distance(truth_at(truth[player], kick_t), ball_at_kick.x_mm, ball_at_kick.y_mm) < 350) kicker = player;
  }
  ASSERT_NE(kicker, 0) << "no field player stood at the ball when it was kicked at " << kick_t << " s";
  EXPECT_EQ(at(said[kicker], kick_t)->state, "kick");
  const auto rolled = truth_at(ball, kick_t + 3);
  const double dx = rolled.x_mm - ball_at_kick.x_mm, dy = rolled.y_mm - ball_at_kick.y_mm;
  EXPECT_GT(std::hypot(dx, dy), 2000.0);
  const double goal_x = field.dimensions().length / 2;
  const double towards_goal = std::atan2(0 - ball_at_kick.y_mm, goal_x - ball_at_kick.x_mm);
  EXPECT_LT(std::abs(std::remainder(std::atan2(dy, dx) - towards_goal, 2 * M_PI)), 20 * M_PI / 180);

  // The kicker's perception takes its own kick from the motion board: its
  // ball estimate goes along with the ball at once, though the ball rolls
  // from its feet, below its camera: 96 mm measured at worst; without the
  // kick the estimate stays where the ball lay until the next sighting
  // (968 mm behind). Its next team message tells the teammates, whose
  // estimates follow the ball as well (without it, 1300 mm behind at worst).
  const auto worst_ball_error = [&](int player, double from_s, double to_s) {
    std::ifstream world_log(out / "estimate" / ("world_1_" + std::to_string(player) + ".jsonl"));
    double worst = 0.0;
    int samples_rolling = 0;
    for (std::string line; std::getline(world_log, line);) {
      const auto j = nlohmann::json::parse(line);
      const double t = j["t"].get<double>();
      if (t < from_s || t > to_s || !j.contains("ball")) continue;
      const auto& p = j["ball"]["position"];
      worst = std::max(worst, distance(truth_at(ball, t), p[0].get<double>(), p[1].get<double>()));
      ++samples_rolling;
    }
    EXPECT_GT(samples_rolling, 10) << "player " << player;
    return worst;
  };
  EXPECT_LT(worst_ball_error(kicker, kick_t + 0.1, kick_t + 0.6), 250.0)
      << "the kicker's ball estimate in the 0.5 s after its kick";
  for (int player = 1; player <= 3; ++player) {
    EXPECT_LT(worst_ball_error(player, kick_t + 0.6, kick_t + 2.0), 250.0)
        << "player " << player << "'s ball estimate 0.6-2 s after the kick (the kicker is " << kicker << ")";
  }

  // The penalised robot stops, and plays again after its penalty.
  for (double t = kPenaltyStarts_s + 0.2; t < kPenaltyEnds_s; t += 0.5) {
    EXPECT_EQ(at(said[3], t)->state, "penalised") << "t " << t;
  }
  const auto taken_off = truth_at(truth[3], kPenaltyTeleport_s + 0.1);
  EXPECT_LT(distance(truth_at(truth[3], kPenaltyEnds_s - 0.1), taken_off.x_mm, taken_off.y_mm), 5.0);
  EXPECT_NE(at(said[3], kPenaltyEnds_s + 1.5)->state, "penalised");

  // While penalised its own pose is unknown (the referee carries it at a
  // time no one tells it): none is published, and it sends the team nothing. Back on the field it starts
  // again from a sideline, and finds which one.
  const auto estimate = eval::read_tum(out / "estimate" / "robot_1_3.tum");
  int published_while_penalised = 0;
  for (const auto& p : estimate) published_while_penalised += p.t_s > kPenaltyStarts_s + 0.1 && p.t_s < kPenaltyEnds_s - 0.1;
  EXPECT_EQ(published_while_penalised, 0);
  // Nor do its teammates claim to know where it is.
  for (int player = 1; player <= 2; ++player) {
    std::ifstream mates_world(out / "estimate" / ("world_1_" + std::to_string(player) + ".jsonl"));
    int listed_while_penalised = 0;
    for (std::string line; std::getline(mates_world, line);) {
      const auto j = nlohmann::json::parse(line);
      const double t = j["t"].get<double>();
      if (t < kPenaltyStarts_s + 0.2 || t > kPenaltyEnds_s - 0.2) continue;
      for (const auto& m : j["teammates"]) listed_while_penalised += m["player"] == 3;
    }
    EXPECT_EQ(listed_while_penalised, 0) << "player " << player;
  }

  // Its first frame back is a keyframe, though it was carried standing
  // still: the sideline it stands at is found at once.
  std::ifstream world(out / "estimate" / "world_1_3.jsonl");
  std::optional<nlohmann::json> first_back;
  for (std::string line; std::getline(world, line) && !first_back;) {
    auto j = nlohmann::json::parse(line);
    if (j["t"].get<double>() > kPenaltyStarts_s + 0.1 && j.contains("own")) first_back = std::move(j);
  }
  ASSERT_TRUE(first_back) << "no estimate after the penalty";
  const double back_s = (*first_back)["t"].get<double>();
  EXPECT_GT(back_s, kPenaltyEnds_s - 0.1);
  EXPECT_EQ((*first_back)["keyframe"], 1);
  const auto& own = (*first_back)["own"];
  EXPECT_LT(distance(truth_at(truth[3], back_s), own[0].get<double>(), own[1].get<double>()), 300.0) << "at " << back_s;
  // A failed run stays for a look (the game is not repeatable under load).
  if (HasFailure()) {
    std::cerr << "the run is in " << out << "\n";
  } else {
    fs::remove_all(out);
  }
}

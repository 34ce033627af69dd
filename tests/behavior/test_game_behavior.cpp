// The game behavior's parts, called directly: the GameController's
// situation, the planner's roles, walking around robots, the striker's
// state machine, and what each game state makes a robot do.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "slat/behavior/game_behavior.hpp"
#include "slat/behavior/game_situation.hpp"
#include "slat/behavior/roles.hpp"
#include "slat/behavior/walk_to.hpp"
#include "slat/core/config.hpp"
#include "slat/testing/source_tree.hpp"

using namespace slat;
using namespace slat::behavior;
namespace fs = std::filesystem;

namespace {


core::FieldDimensions field() { return core::FieldModel::load(test::config_dir()).dimensions(); }

TeamView view_of(int player, core::RobotPose pose, std::vector<TeammateOnField> teammates = {},
                 std::optional<FieldPoint> ball = std::nullopt) {
  TeamView v;
  v.own_player = player;
  v.own_pose = pose;
  v.teammates = std::move(teammates);
  if (ball) v.ball = BallOnField{*ball, Eigen::Vector2d::Zero(), 0.1};
  return v;
}

net::GameControllerState packet(net::GameState state, int team = 1) {
  net::GameControllerState g;
  g.valid = 1;
  g.state = state;
  g.kicking_team = 2;
  g.teams[0].team_number = static_cast<std::uint8_t>(team);
  g.teams[0].goalkeeper = 4;
  g.teams[0].players[2].penalty = 2;  // player 3
  g.teams[1].team_number = static_cast<std::uint8_t>(team == 1 ? 2 : 1);
  g.own_team_index = 0;
  return g;
}

}  // namespace

TEST(GameSituation, WithoutAGameControllerTheRobotPlays) {
  const auto s = read_situation(net::GameControllerState{}, 1, 2);
  EXPECT_EQ(s.phase, net::GameState::playing);
  EXPECT_FALSE(s.penalised);
  EXPECT_FALSE(s.from_gamecontroller);
}

TEST(GameSituation, ReadsStatePenaltiesKickoffAndGoalkeeper) {
  const auto three = read_situation(packet(net::GameState::ready), 1, 3);
  EXPECT_EQ(three.phase, net::GameState::ready);
  EXPECT_TRUE(three.penalised);
  EXPECT_FALSE(three.own_kickoff);  // team 2 kicks off
  EXPECT_EQ(three.goalkeeper, 4);
  const auto two = read_situation(packet(net::GameState::playing), 1, 2);
  EXPECT_EQ(two.phase, net::GameState::playing);
  EXPECT_FALSE(two.penalised);
  EXPECT_TRUE(two.penalised_players[3]);
  EXPECT_EQ(net::to_string(read_situation(packet(net::GameState::standby), 1, 2).phase), "standby");
}

TEST(Roles, KeeperIsTheGoalkeeperAndTheNearestFieldPlayerStrikes) {
  GameSituation game;  // goalkeeper 1
  const FieldPoint ball{1000, 500};
  const auto view = view_of(2, {-2000, 0, 0},
                            {{1, {-4200, 0, 0}}, {3, {600, 400, 0}}, {4, {-1000, -1500, 0}}}, ball);
  const auto roles = assign_roles(view, game, std::nullopt, {});
  ASSERT_EQ(roles.size(), 4u);
  EXPECT_EQ(roles.at(1), Role::keeper);
  EXPECT_EQ(roles.at(3), Role::striker);
  EXPECT_EQ(roles.at(2), Role::defender);  // farthest back of the others
  EXPECT_EQ(roles.at(4), Role::supporter);
}

TEST(Roles, TheCurrentStrikerKeepsTheRoleUntilAnotherIsClearlyFaster) {
  GameSituation game;
  const FieldPoint ball{0, 0};
  // Player 3 is 200 mm nearer (1 s at 200 mm/s), less than the 2 s bonus.
  const auto close = view_of(2, {-1000, 0, 0}, {{3, {-800, 0, 0}}}, ball);
  EXPECT_EQ(assign_roles(close, game, 2, {}).at(2), Role::striker);
  EXPECT_EQ(assign_roles(close, game, std::nullopt, {}).at(3), Role::striker);
  // 1 m nearer (5 s): the role goes over.
  const auto far = view_of(2, {-1800, 0, 0}, {{3, {-800, 0, 0}}}, ball);
  EXPECT_EQ(assign_roles(far, game, 2, {}).at(3), Role::striker);
}

TEST(Roles, TeammatesWithTheSameViewAgreeAndPenalisedOnesHaveNoRole) {
  GameSituation game;
  game.penalised_players[4] = true;
  const FieldPoint ball{500, -300};
  const core::RobotPose p2{-1500, 800, 0}, p3{-300, -1200, 1.0}, p4{200, -300, 3.1};
  const auto from2 = assign_roles(view_of(2, p2, {{3, p3}, {4, p4}}, ball), game, std::nullopt, {});
  const auto from3 = assign_roles(view_of(3, p3, {{2, p2}, {4, p4}}, ball), game, std::nullopt, {});
  EXPECT_EQ(from2, from3);
  EXPECT_FALSE(from2.contains(4));
  EXPECT_EQ(from2.at(3), Role::striker);
}

TEST(WalkTo, StandsWhenArrivedTurnsFirstWhenTheTargetIsBehind) {
  const WalkToParams p;
  EXPECT_EQ(walk_to({100, 0, 0}, {120, 10, 0.05}, {}, p).mode, motion::MotionMode::stand);
  const auto behind = walk_to({0, 0, 0}, {-2000, 0, 0}, {}, p);
  EXPECT_EQ(behind.mode, motion::MotionMode::walk);
  EXPECT_DOUBLE_EQ(behind.vx_mm_s, 0.0);
  EXPECT_NE(behind.omega_rad_s, 0.0);
  const auto ahead = walk_to({0, 0, 0}, {2000, 0, 0}, {}, p);
  EXPECT_NEAR(ahead.vx_mm_s, p.max_speed_mm_s, 1e-9);
  EXPECT_NEAR(ahead.vy_mm_s, 0.0, 1e-9);
}

TEST(WalkTo, GoesAroundARobotOnTheWayButNotAroundOneBehind) {
  const WalkToParams p;
  const std::vector<FieldPoint> on_the_way{{400, 50}};  // a bit to the left of the way
  const auto around = walk_to({0, 0, 0}, {2000, 0, 0}, on_the_way, p);
  EXPECT_LT(around.vy_mm_s, -20.0);  // sidesteps to the right, away from it
  const std::vector<FieldPoint> behind{{-300, 50}};
  EXPECT_NEAR(walk_to({0, 0, 0}, {2000, 0, 0}, behind, p).vy_mm_s, 0.0, 1e-9);
}

TEST(Striker, KicksWithTheFootTheBallLiesAtAndWaitsForTheKickToEnd) {
  StrikerParams sp;
  Striker striker(field(), sp, {});
  // The robot stands at the kick spot for the left foot, facing the goal.
  const FieldPoint ball{1000, 0};
  const auto view = view_of(2, {1000 - sp.behind_ball_mm, -sp.foot_offset_mm, 0}, {}, ball);
  auto i = striker.step(view, motion::Action::stand, 10.0);
  EXPECT_EQ(striker.state(), Striker::State::kick);
  EXPECT_EQ(i.request.mode, motion::MotionMode::kick_left);
  // Motion stops walking, then plays it: the striker stops asking.
  i = striker.step(view, motion::Action::walk, 10.1);
  EXPECT_EQ(i.request.mode, motion::MotionMode::kick_left);
  i = striker.step(view, motion::Action::kick_left, 10.5);
  EXPECT_EQ(i.request.mode, motion::MotionMode::stand);
  EXPECT_STREQ(i.state, "kick");
  // The kick is over and the ball rolled away: after it.
  const auto kicked = view_of(2, view.own_pose, {}, FieldPoint{3000, 0});
  i = striker.step(kicked, motion::Action::stand, 12.5);
  EXPECT_EQ(striker.state(), Striker::State::go_to_ball);
  // Mirrored: the right foot.
  Striker right(field(), sp, {});
  right.step(view_of(2, {1000 - sp.behind_ball_mm, sp.foot_offset_mm, 0}, {}, ball), motion::Action::stand, 0);
  EXPECT_EQ(right.state(), Striker::State::kick);
}

TEST(Striker, GoesAroundABallItStandsInFrontOfAndSearchesWithoutOne) {
  Striker striker(field(), {}, {});
  const FieldPoint ball{0, 0};
  const auto i = striker.step(view_of(2, {800, 300, 3.14}, {}, ball), motion::Action::stand, 0);
  EXPECT_EQ(striker.state(), Striker::State::go_to_ball);
  EXPECT_LT(i.target.x(), 0.0);  // behind the ball, seen from the opponent goal
  EXPECT_GT(i.target.y(), 0.0);  // on the robot's side
  const auto search = striker.step(view_of(2, {800, 300, 0}), motion::Action::stand, 1);
  EXPECT_EQ(striker.state(), Striker::State::search);
  EXPECT_GT(search.request.omega_rad_s, 0.0);
  EXPECT_EQ(search.request.head_mode, motion::HeadMode::scan);
}

TEST(Striker, WaitsOnTheFieldForABallOutBesideTheGoalAndGoesForItWhenItIsBack) {
  StrikerParams sp;
  Striker striker(field(), sp, {});
  const FieldPoint out{4700, -1000};  // over the goal line, beside the goal
  const auto wait = striker.step(view_of(2, {3500, -900, 0}, {}, out), motion::Action::walk, 0);
  EXPECT_EQ(striker.state(), Striker::State::wait_ball_out);
  EXPECT_STREQ(wait.state, "wait_ball_out");
  EXPECT_NEAR(wait.target.x(), 4500 - sp.wait_inside_mm, 1e-9);
  EXPECT_NEAR(wait.target.y(), -1000, 1e-9);
  EXPECT_NEAR(wait.target.theta(), 0.0, 1e-9);  // facing it
  const FieldPoint in_goal{4700, 200};
  striker.step(view_of(2, {3500, -900, 0}, {}, in_goal), motion::Action::walk, 1);
  EXPECT_EQ(striker.state(), Striker::State::wait_ball_out);
  // Just in play, 15 mm inside the line's outer edge by the ball's radius:
  // not yet back for a striker that waits for it.
  striker.step(view_of(2, {4200, -1000, 0}, {}, FieldPoint{4560, -1000}), motion::Action::walk, 1.5);
  EXPECT_EQ(striker.state(), Striker::State::wait_ball_out);
  // The referee put it back: after it.
  striker.step(view_of(2, {4200, -1000, 0}, {}, FieldPoint{4000, -1000}), motion::Action::walk, 2);
  EXPECT_NE(striker.state(), Striker::State::wait_ball_out);
}

TEST(Striker, GivesUpAKickThatMotionNeverStarts) {
  StrikerParams sp;
  Striker striker(field(), sp, {});
  const auto view = view_of(2, {1000 - sp.behind_ball_mm, -sp.foot_offset_mm, 0}, {}, FieldPoint{1000, 0});
  striker.step(view, motion::Action::stand, 0);
  ASSERT_EQ(striker.state(), Striker::State::kick);
  striker.step(view, motion::Action::walk, sp.kick_timeout_s + 0.1);
  // Gave up and started over: at the spot again, it asks anew.
  EXPECT_EQ(striker.state(), Striker::State::kick);
  EXPECT_EQ(striker.step(view, motion::Action::walk, sp.kick_timeout_s + 0.2).request.mode,
            motion::MotionMode::kick_left);
}

TEST(GameBehavior, EachGameStateMakesTheRobotDoWhatTheRulesAsk) {
  const auto f = field();
  GameBehavior game(f, load_game_params(test::config_dir(), f));
  const auto view = view_of(2, {-1000, -3000, 1.57}, {}, FieldPoint{0, 0});
  GameSituation s;
  s.phase = net::GameState::initial;
  EXPECT_EQ(game.step(s, view, motion::Action::stand, 0).request.mode, motion::MotionMode::stand);
  s.phase = net::GameState::ready;
  const auto ready = game.step(s, view, motion::Action::stand, 1);
  EXPECT_EQ(ready.request.mode, motion::MotionMode::walk);
  EXPECT_EQ(ready.state, "walk_to_ready");
  EXPECT_TRUE(ready.target.is_approx(game.ready_pose(2, true), 1e-6, 1e-9));
  s.own_kickoff = false;
  const auto theirs = game.ready_pose(2, false);
  EXPECT_GT(theirs.position().norm(), f.centre_circle_diameter / 2);  // outside the circle
  s.phase = net::GameState::set;
  EXPECT_EQ(game.step(s, view, motion::Action::stand, 2).request.mode, motion::MotionMode::stand);
  s.phase = net::GameState::playing;
  const auto playing = game.step(s, view, motion::Action::stand, 3);
  EXPECT_EQ(playing.role, "striker");
  EXPECT_EQ(playing.request.mode, motion::MotionMode::walk);
  s.penalised = true;
  const auto penalised = game.step(s, view, motion::Action::stand, 4);
  EXPECT_EQ(penalised.state, "penalised");
  EXPECT_EQ(penalised.request.mode, motion::MotionMode::stand);
}

TEST(GameBehavior, AReadyPositionInTheOpponentHalfIsRefusedWithFileAndLine) {
  const auto dir = fs::temp_directory_path() / ("slat-test-behavior-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "behavior.yaml") << "ready_positions:\n  own_kickoff:\n    - [-4200, 0, 0]\n    - [500, 0, 0]\n"
                                          "  their_kickoff:\n    - [-4200, 0, 0]\n";
  try {
    load_game_params(dir, field());
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("behavior.yaml:4"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("own half"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(GameBehavior, InTheOpponentsSetPlayTheStrikerWaitsOutsideTheRulesDistance) {
  const auto f = field();
  GameBehavior game(f, load_game_params(test::config_dir(), f));
  const FieldPoint ball{1000, 500};
  const auto view = view_of(2, {0, 0, 0}, {}, ball);
  auto gc = packet(net::GameState::playing);
  gc.set_play = 4;  // kick-in
  gc.teams[0].players[2].penalty = 0;
  const auto theirs = read_situation(gc, 1, 2);  // team 2 kicks
  ASSERT_EQ(theirs.set_play, 4);
  ASSERT_FALSE(theirs.set_play_ours);
  const auto wait = game.step(theirs, view, motion::Action::stand, 0);
  EXPECT_EQ(wait.role, "striker");
  EXPECT_EQ(wait.state, "wait_set_play");
  EXPECT_GE((wait.target.position() - ball).norm(), 750.0);
  EXPECT_LT(wait.target.x(), ball.x);  // on the own goal's side of it
  gc.kicking_team = 1;
  const auto ours = game.step(read_situation(gc, 1, 2), view, motion::Action::stand, 1);
  EXPECT_EQ(ours.state, "go_to_ball");
}

TEST(GameBehavior, APositioningRoleFarFromItsPlaceReturns) {
  const auto f = field();
  const auto far = keep_goal(view_of(1, {0, 0, 0}), f, {});
  EXPECT_STREQ(far.state, "return");
  const auto home = keep_goal(view_of(1, {-4200, 0, 0}), f, {});
  EXPECT_STREQ(home.state, "keep_goal");
}

#include "slat/core/field.hpp"

#include "slat/core/angle.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <algorithm>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include "slat/testing/source_tree.hpp"

namespace slat::core {
namespace {

using P = Point2<FieldFrame>;


const FieldCorner* corner_at(const FieldModel& field, const P& p) {
  for (const auto& c : field.corners()) {
    if (c.position.is_approx(p, 1e-6)) return &c;
  }
  return nullptr;
}

P step(const P& from, double direction, double length) {
  return from + length * Eigen::Vector2d(std::cos(direction), std::sin(direction));
}

TEST(Field, LoadsTheSplFieldFromConfig) {
  const FieldModel field = FieldModel::load(test::config_dir());
  const FieldDimensions& d = field.dimensions();
  EXPECT_DOUBLE_EQ(d.length, 9000.0);
  EXPECT_DOUBLE_EQ(d.width, 6000.0);
  EXPECT_DOUBLE_EQ(d.line_width, 50.0);
  EXPECT_DOUBLE_EQ(d.border_strip_width, 700.0);
  EXPECT_DOUBLE_EQ(d.centre_circle_diameter, 1500.0);
  EXPECT_DOUBLE_EQ(d.penalty_area_length, 1650.0);
  EXPECT_DOUBLE_EQ(d.penalty_area_width, 4000.0);
  EXPECT_DOUBLE_EQ(d.goal_area_length, 600.0);
  EXPECT_DOUBLE_EQ(d.goal_area_width, 2200.0);
  EXPECT_DOUBLE_EQ(d.penalty_mark_distance, 1300.0);
  EXPECT_DOUBLE_EQ(d.penalty_mark_size, 100.0);
  EXPECT_DOUBLE_EQ(d.goal_inner_width, 1500.0);
  EXPECT_DOUBLE_EQ(d.goal_post_diameter, 100.0);
  EXPECT_DOUBLE_EQ(d.goal_height, 800.0);
  EXPECT_DOUBLE_EQ(d.ball_diameter, 100.0);
  // The defaults are the same field.
  const FieldDimensions spl;
  EXPECT_DOUBLE_EQ(spl.length, d.length);
  EXPECT_DOUBLE_EQ(spl.penalty_area_length, d.penalty_area_length);
  EXPECT_FALSE(spl.problem().has_value());
}

TEST(Field, Lines) {
  const FieldModel field = FieldModel::from_dimensions({});
  ASSERT_EQ(field.lines().size(), 17u);
  std::map<LineKind, int> kinds;
  double total = 0.0;
  for (const auto& l : field.lines()) {
    ++kinds[l.kind];
    total += l.segment.length();
  }
  EXPECT_EQ(kinds[LineKind::Sideline], 2);
  EXPECT_EQ(kinds[LineKind::GoalLine], 2);
  EXPECT_EQ(kinds[LineKind::HalfwayLine], 1);
  EXPECT_EQ(kinds[LineKind::PenaltyAreaFront], 2);
  EXPECT_EQ(kinds[LineKind::PenaltyAreaSide], 4);
  EXPECT_EQ(kinds[LineKind::GoalAreaFront], 2);
  EXPECT_EQ(kinds[LineKind::GoalAreaSide], 4);
  // 2*9000 + 3*6000 + 2*(4000 + 2*1650) + 2*(2200 + 2*600)
  EXPECT_DOUBLE_EQ(total, 18000.0 + 18000.0 + 14600.0 + 6800.0);
  EXPECT_DOUBLE_EQ(field.centre_circle().radius, 750.0);
  EXPECT_EQ(field.centre_circle().centre, P(0.0, 0.0));
}

// L: 4 field corners + 2 per penalty area + 2 per goal area = 12.
// T: penalty-area and goal-area side lines meet each goal line (4 per goal
//    line = 8), the halfway line meets both sidelines (2) = 10.
// X: the centre circle crosses the halfway line twice = 2.
TEST(Field, CornerCountsFollowFromTheGeometry) {
  const FieldModel field = FieldModel::from_dimensions({});
  EXPECT_EQ(field.count(CornerType::L), 12u);
  EXPECT_EQ(field.count(CornerType::T), 10u);
  EXPECT_EQ(field.count(CornerType::X), 2u);
  EXPECT_EQ(field.corners().size(), 24u);
}

TEST(Field, CornerPositionsAndDirections) {
  const FieldModel field = FieldModel::from_dimensions({});
  struct Expected {
    P at;
    CornerType type;
    double direction;
  };
  const Expected expected[] = {
      {{4500, 3000}, CornerType::L, -3 * kPi / 4},  {{4500, -3000}, CornerType::L, 3 * kPi / 4},
      {{-4500, 3000}, CornerType::L, -kPi / 4},     {{-4500, -3000}, CornerType::L, kPi / 4},
      {{2850, 2000}, CornerType::L, -kPi / 4},      {{2850, -2000}, CornerType::L, kPi / 4},
      {{-2850, 2000}, CornerType::L, -3 * kPi / 4}, {{-2850, -2000}, CornerType::L, 3 * kPi / 4},
      {{3900, 1100}, CornerType::L, -kPi / 4},      {{3900, -1100}, CornerType::L, kPi / 4},
      {{-3900, 1100}, CornerType::L, -3 * kPi / 4}, {{-3900, -1100}, CornerType::L, 3 * kPi / 4},
      {{4500, 2000}, CornerType::T, kPi},           {{4500, -2000}, CornerType::T, kPi},
      {{4500, 1100}, CornerType::T, kPi},           {{4500, -1100}, CornerType::T, kPi},
      {{-4500, 2000}, CornerType::T, 0},            {{-4500, -2000}, CornerType::T, 0},
      {{-4500, 1100}, CornerType::T, 0},            {{-4500, -1100}, CornerType::T, 0},
      {{0, 3000}, CornerType::T, -kPi / 2},         {{0, -3000}, CornerType::T, kPi / 2},
      {{0, 750}, CornerType::X, 0},                 {{0, -750}, CornerType::X, 0},
  };
  for (const auto& e : expected) {
    const FieldCorner* c = corner_at(field, e.at);
    ASSERT_NE(c, nullptr) << e.at.x << ", " << e.at.y;
    EXPECT_EQ(c->type, e.type) << e.at.x << ", " << e.at.y;
    EXPECT_NEAR(angle_difference(c->direction, e.direction), 0.0, 1e-9) << e.at.x << ", " << e.at.y;
  }
}

// Whatever the corner, its arms must lie on line markings.
TEST(Field, CornerArmsLieOnLines) {
  const FieldModel field = FieldModel::from_dimensions({});
  for (const auto& c : field.corners()) {
    std::vector<double> arms;
    switch (c.type) {
      case CornerType::L: arms = {c.direction - kPi / 4, c.direction + kPi / 4}; break;
      case CornerType::T: arms = {c.direction, c.direction - kPi / 2, c.direction + kPi / 2}; break;
      case CornerType::X:
        arms = {c.direction, c.direction + kPi / 2, c.direction + kPi, c.direction - kPi / 2};
        break;
    }
    for (const double a : arms) {
      // Short arms, so that the circle's curvature stays within tolerance.
      EXPECT_LT(field.distance_to_nearest_line(step(c.position, a, 50.0)), 2.0)
          << c.position.x << ", " << c.position.y;
    }
    // Between two arms there is no line (the diagonal of an L points inside).
    EXPECT_GT(field.distance_to_nearest_line(step(c.position, arms[0] + kPi / 4, 100.0)), 10.0);
  }
}

TEST(Field, MarksPostsAndAreas) {
  const FieldModel field = FieldModel::from_dimensions({});
  EXPECT_EQ(field.penalty_marks()[0], P(-3200.0, 0.0));
  EXPECT_EQ(field.penalty_marks()[1], P(3200.0, 0.0));
  EXPECT_EQ(field.centre_mark(), P(0.0, 0.0));
  const auto& posts = field.goal_posts();
  EXPECT_EQ(posts[0].position, P(-4525.0, -800.0));
  EXPECT_EQ(posts[1].position, P(-4525.0, 800.0));
  EXPECT_EQ(posts[2].position, P(4525.0, -800.0));
  EXPECT_EQ(posts[3].position, P(4525.0, 800.0));
  EXPECT_EQ(posts[3].side, FieldSide::Opponent);
  EXPECT_TRUE(posts[3].left);
  EXPECT_EQ(posts[0].side, FieldSide::Own);
  EXPECT_FALSE(posts[0].left);
  // Inner faces are goal_inner_width apart.
  EXPECT_DOUBLE_EQ(posts[3].position.y - posts[2].position.y - 100.0, 1500.0);
  const FieldRect f = field.field_area();
  EXPECT_DOUBLE_EQ(f.x_max, 4500.0);
  EXPECT_DOUBLE_EQ(f.y_min, -3000.0);
  const FieldRect carpet = field.carpet_area();
  EXPECT_DOUBLE_EQ(carpet.x_min, -5200.0);
  EXPECT_DOUBLE_EQ(carpet.y_max, 3700.0);
  EXPECT_TRUE(f.contains({4500.0, 0.0}));
  EXPECT_FALSE(f.contains({4600.0, 0.0}));
  EXPECT_TRUE(carpet.contains({4600.0, 0.0}));
}

TEST(Field, DistanceToNearestLine) {
  const FieldModel field = FieldModel::from_dimensions({});
  EXPECT_NEAR(field.distance_to_nearest_line({0.0, 0.0}), 0.0, 1e-9);  // the halfway line
  EXPECT_NEAR(field.distance_to_nearest_line({300.0, 0.0}), 300.0, 1e-9);
  EXPECT_NEAR(field.distance_to_nearest_line({700.0, 0.0}), 50.0, 1e-9);  // to the circle
  EXPECT_NEAR(field.distance_to_nearest_line({0.0, 1000.0}), 0.0, 1e-9);  // on the halfway line
  EXPECT_NEAR(field.distance_to_nearest_line({1000.0, 1000.0}), std::hypot(1000.0, 1000.0) - 750.0, 1e-9);
  EXPECT_NEAR(field.distance_to_nearest_line({4000.0, 0.0}), 100.0, 1e-9);  // goal area front
  EXPECT_NEAR(field.distance_to_nearest_line({4500.0, 2500.0}), 0.0, 1e-9);
  EXPECT_NEAR(field.distance_to_nearest_line({-4000.0, 2800.0}), 200.0, 1e-9);  // sideline
  EXPECT_NEAR(field.distance_to_nearest_line({5000.0, 3500.0}), std::hypot(500.0, 500.0), 1e-9);
}

TEST(Field, ABallIsOutWhollyBeyondALineAndInAGoalBetweenThePosts) {
  const core::FieldDimensions f;  // 9 x 6 m, lines 50 mm, ball 100 mm, mouth 1500 mm
  using core::BallPlace;
  const auto at = [&](double x, double y) { return f.ball_place({x, y}); };
  EXPECT_EQ(at(0, 0), BallPlace::in_play);
  EXPECT_EQ(at(4570, 0), BallPlace::in_play);  // touching the goal line's outer edge
  EXPECT_EQ(at(4580, 0), BallPlace::goal);
  EXPECT_EQ(at(-4580, -700), BallPlace::goal);
  EXPECT_EQ(at(4580, 760), BallPlace::out);    // beside the post's inner face
  EXPECT_EQ(at(1000, 3070), BallPlace::in_play);
  EXPECT_EQ(at(1000, -3080), BallPlace::out);
  EXPECT_EQ(at(4580, 3080), BallPlace::out);   // over both, at the corner
  EXPECT_EQ(f.ball_place({4560, 0}, -50), BallPlace::goal);  // a margin moves the boundary
  EXPECT_EQ(f.ball_place({4600, 0}, 50), BallPlace::in_play);
  EXPECT_TRUE(f.inside_lines({5000, -3500}, 300).is_approx({4200, -2700}));
  EXPECT_TRUE(f.inside_lines({100, 200}, 300).is_approx({100, 200}));
}

TEST(Field, InconsistentDimensionsAreRejected) {
  FieldDimensions d;
  d.goal_area_width = 4500.0;
  try {
    FieldModel::from_dimensions(d);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(),
                 "field dimensions: goal_area.width: expected a number < penalty_area.width "
                 "(4000), got '4500'");
  }
  FieldDimensions negative;
  negative.ball_diameter = -1.0;
  EXPECT_THROW(FieldModel::from_dimensions(negative), std::invalid_argument);
}

class BadFieldYaml : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("slat_test_field_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    std::ifstream in(test::config_dir() / "field.yaml");
    std::stringstream ss;
    ss << in.rdbuf();
    text_ = ss.str();
    ASSERT_FALSE(text_.empty());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // The message of loading field.yaml after replacing the first `from` by
  // `to`, and the line (1-based) where the replacement happened.
  std::pair<std::string, int> load_with(const std::string& from, const std::string& to) {
    const std::size_t at = text_.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    const auto offset = static_cast<std::ptrdiff_t>(at);
    const int line = 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + offset, '\n'));
    std::string changed = text_;
    changed.replace(at, from.size(), to);
    std::ofstream(dir_ / "field.yaml") << changed;
    try {
      FieldModel::load(dir_);
    } catch (const ConfigError& e) {
      return {e.what(), line};
    }
    return {"", line};
  }
  std::string file() const { return (dir_ / "field.yaml").string(); }

  std::filesystem::path dir_;
  std::string text_;
};

TEST_F(BadFieldYaml, NegativeWidth) {
  const auto [message, line] = load_with("width: 6000", "width: -6000");
  EXPECT_EQ(message, file() + ":" + std::to_string(line) +
                         ": field.width: expected a positive number, got '-6000'");
}

TEST_F(BadFieldYaml, NotANumber) {
  const auto [message, line] = load_with("height: 800", "height: tall");
  EXPECT_EQ(message, file() + ":" + std::to_string(line) +
                         ": goal.height: expected a positive number, got 'tall'");
}

TEST_F(BadFieldYaml, MisspeltKey) {
  // Reported as missing, at the line of its section; the misspelt key would
  // be reported as unknown once the missing one is fixed.
  const auto section_line = load_with("field:", "field:").second;
  const auto [message, line] = load_with("line_width: 50", "line_widht: 50");
  EXPECT_GT(line, section_line);
  EXPECT_EQ(message, file() + ":" + std::to_string(section_line) +
                         ": field.line_width: missing required key");
}

TEST_F(BadFieldYaml, UnknownKey) {
  const auto [message, line] = load_with("  height: 800", "  height: 800\n  depth: 500");
  EXPECT_EQ(message, file() + ":" + std::to_string(line + 1) + ": goal.depth: unknown key");
}

TEST_F(BadFieldYaml, InconsistentAreas) {
  const auto [message, line] = load_with("width: 2200", "width: 4200");
  EXPECT_EQ(message, file() + ":" + std::to_string(line) +
                         ": goal_area.width: expected a number < penalty_area.width (4000), got '4200'");
}

TEST_F(BadFieldYaml, MissingFile) {
  const std::string missing = (dir_ / "nowhere" / "field.yaml").string();
  try {
    FieldModel::load(dir_ / "nowhere");
    FAIL() << "no exception";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), missing + ": cannot read file: No such file or directory");
  }
}

}  // namespace
}  // namespace slat::core

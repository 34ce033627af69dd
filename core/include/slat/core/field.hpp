#pragma once
// The SPL field, shared by perception (what lines and corners to expect),
// localization, the simulator (what to draw) and behavior (where the goals
// are). Built from config/field.yaml; everything is in FieldFrame, in mm.
//
// As in the SPL rules, dimensions are measured to the centre of the painted
// lines, and every segment here runs along a line's centre.
#include "slat/core/config.hpp"
#include "slat/core/frames.hpp"
#include "slat/core/point.hpp"
#include "slat/core/segment.hpp"

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace slat::core {

/// Where a ball lies by the rules: in play, out (wholly over the outer
/// edge of a sideline or goal line), or in a goal (wholly over a goal line,
/// between the posts).
enum class BallPlace { in_play, out, goal };

/// The field's measures in mm; the defaults are the SPL field.
struct FieldDimensions {
  double length = 9000.0;  ///< goal line to goal line
  double width = 6000.0;   ///< sideline to sideline
  double line_width = 50.0;
  double border_strip_width = 700.0;  ///< carpet beyond the outer lines
  double centre_circle_diameter = 1500.0;
  double penalty_area_length = 1650.0;  ///< along x, from the goal line
  double penalty_area_width = 4000.0;   ///< along y
  double goal_area_length = 600.0;
  double goal_area_width = 2200.0;
  double penalty_mark_distance = 1300.0;  ///< goal line to the mark's centre
  double penalty_mark_size = 100.0;       ///< the cross is size x size
  double goal_inner_width = 1500.0;       ///< between the posts' inner faces
  double goal_post_diameter = 100.0;
  double goal_height = 800.0;
  double ball_diameter = 100.0;

  /// What makes a set of dimensions impossible: the config key it concerns
  /// (section.key as in field.yaml) and the message.
  struct Problem {
    std::string section;
    std::string key;
    std::string message;
  };
  /// The first problem found, or nullopt if the dimensions are consistent.
  std::optional<Problem> problem() const;

  /// margin_mm > 0 counts a ball that far beyond the lines still in play
  /// (< 0: it must be that far inside them to count).
  BallPlace ball_place(const Point2<FieldFrame>& ball, double margin_mm = 0.0) const;
  /// The nearest point at least margin_mm inside the outer lines (to their
  /// centres); margin_mm must be below half the field's width.
  Point2<FieldFrame> inside_lines(const Point2<FieldFrame>& p, double margin_mm) const;

  /// Reads the sections field, centre_circle, penalty_area, goal_area,
  /// penalty_mark, goal and ball of a config (the layout of field.yaml) and
  /// checks them; does not check for unknown keys, so that the field can be
  /// part of a larger file.
  static FieldDimensions from_config(const ConfigNode& root);
};

enum class LineKind {
  Sideline,
  GoalLine,
  HalfwayLine,
  PenaltyAreaFront,  ///< the penalty area's line parallel to the goal line
  PenaltyAreaSide,   ///< its lines from the goal line
  GoalAreaFront,
  GoalAreaSide,
};

struct FieldLine {
  Segment2<FieldFrame> segment;
  LineKind kind;
};

/// Junction of lines, named by the shape the lines form.
enum class CornerType { L, T, X };

/// A line junction. direction (rad, FieldFrame, in (-pi, pi]) is
///  - L: the bisector between the two arms, pointing into the corner;
///  - T: along the stem (the line that ends here), away from the junction;
///  - X: along one of the crossing lines, in [0, pi/2) (an X looks the same
///    turned by a quarter).
struct FieldCorner {
  CornerType type;
  Point2<FieldFrame> position;
  double direction;
};

struct Circle {
  Point2<FieldFrame> centre;
  double radius;

  double distance_to(const Point2<FieldFrame>& p) const;
};

/// An axis-aligned rectangle in the field frame.
struct FieldRect {
  double x_min, x_max, y_min, y_max;

  bool contains(const Point2<FieldFrame>& p) const {
    return p.x >= x_min && p.x <= x_max && p.y >= y_min && p.y <= y_max;
  }
};

enum class FieldSide { Own, Opponent };  ///< x < 0, x > 0

struct GoalPost {
  Point2<FieldFrame> position;  ///< centre of the post
  FieldSide side;
  bool left;  ///< y > 0
};

class FieldModel {
 public:
  /// Loads config_dir/field.yaml, rejecting unknown keys.
  static FieldModel load(const std::filesystem::path& config_dir);
  /// Throws std::invalid_argument naming the key if the dimensions are
  /// inconsistent (see FieldDimensions::problem).
  static FieldModel from_dimensions(const FieldDimensions& dimensions);

  const FieldDimensions& dimensions() const { return dims_; }

  /// The 17 line segments: 2 sidelines, 2 goal lines, the halfway line, and
  /// on each side the penalty area's and the goal area's three lines.
  const std::vector<FieldLine>& lines() const { return lines_; }
  const Circle& centre_circle() const { return centre_circle_; }
  /// Every junction of the lines and the centre circle, sorted by type, x, y.
  const std::vector<FieldCorner>& corners() const { return corners_; }
  std::size_t count(CornerType type) const;

  /// [0] own (x < 0), [1] opponent.
  const std::array<Point2<FieldFrame>, 2>& penalty_marks() const { return penalty_marks_; }
  Point2<FieldFrame> centre_mark() const { return {0.0, 0.0}; }
  /// Own right, own left, opponent right, opponent left. The posts stand on
  /// the outer edge of the goal line, their inner faces goal_inner_width apart.
  const std::array<GoalPost, 4>& goal_posts() const { return goal_posts_; }

  /// Inside the outer lines (to their centres).
  FieldRect field_area() const;
  /// The whole carpet: the field area and the border strip.
  FieldRect carpet_area() const;

  /// Distance from p to the centre of the nearest line marking (segments and
  /// centre circle; the penalty and centre marks do not count as lines).
  double distance_to_nearest_line(const Point2<FieldFrame>& p) const;

 private:
  explicit FieldModel(const FieldDimensions& dimensions);

  FieldDimensions dims_;
  std::vector<FieldLine> lines_;
  Circle centre_circle_{};
  std::vector<FieldCorner> corners_;
  std::array<Point2<FieldFrame>, 2> penalty_marks_{};
  std::array<GoalPost, 4> goal_posts_{};
};

}  // namespace slat::core

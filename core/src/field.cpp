#include "slat/core/field.hpp"

#include "slat/core/angle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace slat::core {

namespace {

using P = Point2<FieldFrame>;

// Junctions closer than this to a segment's end count as at its end.
constexpr double kToleranceMm = 1e-6;

std::string quoted(double v) { return "'" + config_detail::format_number(v) + "'"; }

FieldDimensions::Problem less_than(std::string section, std::string key, double value,
                                   const std::string& bound_name, double bound) {
  return {std::move(section), std::move(key),
          "expected a number < " + bound_name + " (" + config_detail::format_number(bound) +
              "), got " + quoted(value)};
}

}  // namespace

// --- dimensions ---------------------------------------------------------------

BallPlace FieldDimensions::ball_place(const P& ball, double margin_mm) const {
  // The lines belong to the field: out is beyond their outer edge by the
  // ball's radius.
  const double beyond = line_width / 2 + ball_diameter / 2 + margin_mm;
  const bool over_goal_line = std::abs(ball.x) > length / 2 + beyond;
  if (!over_goal_line && std::abs(ball.y) <= width / 2 + beyond) return BallPlace::in_play;
  const bool between_posts = std::abs(ball.y) < goal_inner_width / 2;
  return over_goal_line && between_posts ? BallPlace::goal : BallPlace::out;
}

P FieldDimensions::inside_lines(const P& p, double margin_mm) const {
  return {std::clamp(p.x, -length / 2 + margin_mm, length / 2 - margin_mm),
          std::clamp(p.y, -width / 2 + margin_mm, width / 2 - margin_mm)};
}

std::optional<FieldDimensions::Problem> FieldDimensions::problem() const {
  const std::tuple<const char*, const char*, double> all[] = {
      {"field", "length", length},
      {"field", "width", width},
      {"field", "line_width", line_width},
      {"field", "border_strip_width", border_strip_width},
      {"centre_circle", "diameter", centre_circle_diameter},
      {"penalty_area", "length", penalty_area_length},
      {"penalty_area", "width", penalty_area_width},
      {"goal_area", "length", goal_area_length},
      {"goal_area", "width", goal_area_width},
      {"penalty_mark", "distance", penalty_mark_distance},
      {"penalty_mark", "size", penalty_mark_size},
      {"goal", "inner_width", goal_inner_width},
      {"goal", "post_diameter", goal_post_diameter},
      {"goal", "height", goal_height},
      {"ball", "diameter", ball_diameter},
  };
  for (const auto& [section, key, value] : all) {
    if (!(value > 0.0) || !std::isfinite(value)) {
      return Problem{section, key, "expected a positive number, got " + quoted(value)};
    }
  }
  // The areas must nest and stay apart, or the junction list (and every
  // perception model built on it) would describe a different field.
  const double half_length = length / 2.0;
  if (penalty_area_width >= width) {
    return less_than("penalty_area", "width", penalty_area_width, "field.width", width);
  }
  if (goal_area_width >= penalty_area_width) {
    return less_than("goal_area", "width", goal_area_width, "penalty_area.width",
                     penalty_area_width);
  }
  if (goal_area_length >= penalty_area_length) {
    return less_than("goal_area", "length", goal_area_length, "penalty_area.length",
                     penalty_area_length);
  }
  const double room = half_length - centre_circle_diameter / 2.0;
  if (penalty_area_length >= room) {
    return less_than("penalty_area", "length", penalty_area_length,
                     "field.length/2 - centre_circle.diameter/2", room);
  }
  if (centre_circle_diameter >= width) {
    return less_than("centre_circle", "diameter", centre_circle_diameter, "field.width", width);
  }
  if (penalty_mark_distance >= half_length) {
    return less_than("penalty_mark", "distance", penalty_mark_distance, "field.length/2",
                     half_length);
  }
  if (goal_inner_width + 2.0 * goal_post_diameter >= width) {
    return less_than("goal", "inner_width", goal_inner_width,
                     "field.width - 2 * goal.post_diameter", width - 2.0 * goal_post_diameter);
  }
  if (line_width >= goal_area_length) {
    return less_than("field", "line_width", line_width, "goal_area.length", goal_area_length);
  }
  return std::nullopt;
}

FieldDimensions FieldDimensions::from_config(const ConfigNode& root) {
  const auto mm = positive<double>();
  FieldDimensions d;
  const ConfigNode field = root.child("field");
  d.length = field.require<double>("length", mm);
  d.width = field.require<double>("width", mm);
  d.line_width = field.require<double>("line_width", mm);
  d.border_strip_width = field.require<double>("border_strip_width", mm);
  d.centre_circle_diameter = root.child("centre_circle").require<double>("diameter", mm);
  const ConfigNode penalty_area = root.child("penalty_area");
  d.penalty_area_length = penalty_area.require<double>("length", mm);
  d.penalty_area_width = penalty_area.require<double>("width", mm);
  const ConfigNode goal_area = root.child("goal_area");
  d.goal_area_length = goal_area.require<double>("length", mm);
  d.goal_area_width = goal_area.require<double>("width", mm);
  const ConfigNode penalty_mark = root.child("penalty_mark");
  d.penalty_mark_distance = penalty_mark.require<double>("distance", mm);
  d.penalty_mark_size = penalty_mark.require<double>("size", mm);
  const ConfigNode goal = root.child("goal");
  d.goal_inner_width = goal.require<double>("inner_width", mm);
  d.goal_post_diameter = goal.require<double>("post_diameter", mm);
  d.goal_height = goal.require<double>("height", mm);
  d.ball_diameter = root.child("ball").require<double>("diameter", mm);
  if (const auto p = d.problem()) root.child(p->section).fail(p->key, p->message);
  return d;
}

// --- model --------------------------------------------------------------------

double Circle::distance_to(const P& p) const { return std::abs(distance(p, centre) - radius); }

namespace {

std::vector<FieldLine> make_lines(const FieldDimensions& d) {
  const double hx = d.length / 2.0;
  const double hy = d.width / 2.0;
  std::vector<FieldLine> lines = {
      {{P(-hx, -hy), P(hx, -hy)}, LineKind::Sideline},
      {{P(-hx, hy), P(hx, hy)}, LineKind::Sideline},
      {{P(-hx, -hy), P(-hx, hy)}, LineKind::GoalLine},
      {{P(hx, -hy), P(hx, hy)}, LineKind::GoalLine},
      {{P(0.0, -hy), P(0.0, hy)}, LineKind::HalfwayLine},
  };
  // A box in front of a goal: a front line parallel to the goal line and two
  // side lines back to it. s = -1 own half, +1 opponent half.
  const auto add_box = [&](double s, double depth, double box_width, LineKind front,
                           LineKind side) {
    const double x_front = s * (hx - depth);
    const double half_width = box_width / 2.0;
    lines.push_back({{P(x_front, -half_width), P(x_front, half_width)}, front});
    lines.push_back({{P(x_front, -half_width), P(s * hx, -half_width)}, side});
    lines.push_back({{P(x_front, half_width), P(s * hx, half_width)}, side});
  };
  for (const double s : {-1.0, 1.0}) {
    add_box(s, d.penalty_area_length, d.penalty_area_width, LineKind::PenaltyAreaFront,
            LineKind::PenaltyAreaSide);
    add_box(s, d.goal_area_length, d.goal_area_width, LineKind::GoalAreaFront,
            LineKind::GoalAreaSide);
  }
  return lines;
}

double x_direction(const Eigen::Vector2d& along) {
  // An X is symmetric under quarter turns: fold its direction into [0, pi/2).
  const double a = std::fmod(std::atan2(along.y(), along.x()) + 2.0 * kPi, kPi / 2.0);
  return a >= kPi / 2.0 - 1e-12 ? 0.0 : a;
}

// Whether parameter s in [0, 1] along a segment of this length is at an end.
bool at_end(double s, double length) {
  return s * length < kToleranceMm || (1.0 - s) * length < kToleranceMm;
}

// Unit vector from junction j along the segment to its far end.
Eigen::Vector2d arm(const Segment2<FieldFrame>& seg, const P& j) {
  const P far = distance(seg.a, j) > distance(seg.b, j) ? seg.a : seg.b;
  return (far - j).normalized();
}

double heading(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

// Junction of two straight lines, classified by whether it lies at the end of
// none (X), one (T) or both (L) of them. Parallel lines never meet on a field.
std::optional<FieldCorner> junction(const Segment2<FieldFrame>& s1,
                                    const Segment2<FieldFrame>& s2) {
  const Eigen::Vector2d d1 = s1.b - s1.a;
  const Eigen::Vector2d d2 = s2.b - s2.a;
  const double det = d1.x() * d2.y() - d1.y() * d2.x();
  if (std::abs(det) < 1e-9 * d1.norm() * d2.norm()) return std::nullopt;
  const Eigen::Vector2d r = s2.a - s1.a;
  const double t1 = (r.x() * d2.y() - r.y() * d2.x()) / det;
  const double t2 = (r.x() * d1.y() - r.y() * d1.x()) / det;
  const double l1 = d1.norm();
  const double l2 = d2.norm();
  const double slack1 = kToleranceMm / l1;
  const double slack2 = kToleranceMm / l2;
  if (t1 < -slack1 || t1 > 1.0 + slack1 || t2 < -slack2 || t2 > 1.0 + slack2) return std::nullopt;
  const P j = s1.a + t1 * d1;
  const bool end1 = at_end(t1, l1);
  const bool end2 = at_end(t2, l2);
  if (end1 && end2) return FieldCorner{CornerType::L, j, heading(arm(s1, j) + arm(s2, j))};
  if (end1) return FieldCorner{CornerType::T, j, heading(arm(s1, j))};
  if (end2) return FieldCorner{CornerType::T, j, heading(arm(s2, j))};
  return FieldCorner{CornerType::X, j, x_direction(d1)};
}

// Where a straight line crosses the circle; a line that only touches it or
// ends on it is not an X.
void circle_crossings(const Segment2<FieldFrame>& seg, const Circle& c,
                      std::vector<FieldCorner>& out) {
  const Eigen::Vector2d d = seg.b - seg.a;
  const Eigen::Vector2d f = seg.a - c.centre;
  const double a = d.squaredNorm();
  const double b = 2.0 * f.dot(d);
  const double k = f.squaredNorm() - c.radius * c.radius;
  const double disc = b * b - 4.0 * a * k;
  if (disc <= 0.0) return;
  const double root = std::sqrt(disc);
  for (const double t : {(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)}) {
    if (t > 0.0 && t < 1.0 && !at_end(t, std::sqrt(a))) {
      out.push_back({CornerType::X, seg.a + t * d, x_direction(d)});
    }
  }
}

std::vector<FieldCorner> make_corners(const std::vector<FieldLine>& lines, const Circle& circle) {
  std::vector<FieldCorner> corners;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    for (std::size_t j = i + 1; j < lines.size(); ++j) {
      if (auto c = junction(lines[i].segment, lines[j].segment)) corners.push_back(*c);
    }
    circle_crossings(lines[i].segment, circle, corners);
  }
  for (auto& c : corners) c.direction = normalize_angle(c.direction);
  std::sort(corners.begin(), corners.end(), [](const FieldCorner& a, const FieldCorner& b) {
    return std::tie(a.type, a.position.x, a.position.y) <
           std::tie(b.type, b.position.x, b.position.y);
  });
  return corners;
}

}  // namespace

FieldModel::FieldModel(const FieldDimensions& dimensions)
    : dims_(dimensions),
      lines_(make_lines(dimensions)),
      centre_circle_{P(0.0, 0.0), dimensions.centre_circle_diameter / 2.0},
      corners_(make_corners(lines_, centre_circle_)) {
  const double hx = dims_.length / 2.0;
  const double mark_x = hx - dims_.penalty_mark_distance;
  penalty_marks_ = {P(-mark_x, 0.0), P(mark_x, 0.0)};
  // Post centres: on the outer edge of the goal line, half a post outside
  // the goal's inner width.
  const double post_x = hx + dims_.line_width / 2.0;
  const double post_y = dims_.goal_inner_width / 2.0 + dims_.goal_post_diameter / 2.0;
  goal_posts_ = {GoalPost{P(-post_x, -post_y), FieldSide::Own, false},
                 GoalPost{P(-post_x, post_y), FieldSide::Own, true},
                 GoalPost{P(post_x, -post_y), FieldSide::Opponent, false},
                 GoalPost{P(post_x, post_y), FieldSide::Opponent, true}};
}

FieldModel FieldModel::from_dimensions(const FieldDimensions& dimensions) {
  if (const auto p = dimensions.problem()) {
    throw std::invalid_argument("field dimensions: " + p->section + "." + p->key + ": " +
                                p->message);
  }
  return FieldModel(dimensions);
}

FieldModel FieldModel::load(const std::filesystem::path& config_dir) {
  const ConfigNode root = load_config(config_dir, "field.yaml");
  const FieldDimensions dimensions = FieldDimensions::from_config(root);
  root.check_no_unknown_keys();
  return FieldModel(dimensions);
}

std::size_t FieldModel::count(CornerType type) const {
  return static_cast<std::size_t>(std::count_if(
      corners_.begin(), corners_.end(), [type](const FieldCorner& c) { return c.type == type; }));
}

FieldRect FieldModel::field_area() const {
  return {-dims_.length / 2.0, dims_.length / 2.0, -dims_.width / 2.0, dims_.width / 2.0};
}

FieldRect FieldModel::carpet_area() const {
  const double b = dims_.border_strip_width;
  const FieldRect f = field_area();
  return {f.x_min - b, f.x_max + b, f.y_min - b, f.y_max + b};
}

double FieldModel::distance_to_nearest_line(const P& p) const {
  double best = centre_circle_.distance_to(p);
  for (const auto& line : lines_) best = std::min(best, line.segment.distance_to(p));
  return best;
}

}  // namespace slat::core

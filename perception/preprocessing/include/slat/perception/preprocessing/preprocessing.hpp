#pragma once
// Image preprocessing (the keyframe gate's inputs): colour segmentation on a
// half-width class image, the field boundary, field-line candidates (c_SO)
// and moving-object candidates (c_MO). Plain functions with explicit
// parameters; the caller owns every buffer so that a frame allocates nothing.
//
//   YuyvView --segment()--> ClassImage
//   ClassImage + YuyvView --find_field_boundary()--> FieldBoundary
//   ClassImage + FieldBoundary --find_line_candidates()--> LineCandidates
//   ClassImage + FieldBoundary --find_moving_objects()-->  MovingObjectCandidates
#include "slat/core/camera.hpp"
#include "slat/core/yuyv.hpp"
#include "slat/perception/preprocessing/color_table.hpp"
#include "slat/perception/representations.hpp"

#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <vector>

namespace slat::perception::preprocessing {

/// A bad frame (wrong size, odd width, camera of another resolution); the
/// message names what was expected and what was given.
class FrameError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A YUYV frame the caller owns (Y0 U Y1 V per pixel pair): core's view,
/// which detection takes too.
using YuyvView = core::YuyvView;

/// Throws FrameError unless the view is a usable frame of the camera's size.
void check_frame(const YuyvView& frame, const core::CameraModel& camera);

/// One colour class per pixel pair (the pair's mean Y with its U, V): half the
/// width, full height. Rows above the horizon are not classified (other).
struct ClassImage {
  int width = 0;   // pixel pairs per row (frame width / 2)
  int height = 0;  // rows
  int first_ground_row = 0;  // rows above it were not classified
  std::vector<ColorClass> classes;

  ColorClass at(int pair, int row) const {
    return classes[static_cast<std::size_t>(row) * static_cast<std::size_t>(width) +
                   static_cast<std::size_t>(pair)];
  }
  const ColorClass* row_ptr(int row) const {
    return classes.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(width);
  }
};

/// The first row any pixel of which looks at the ground (0 if all do,
/// height if none does).
int first_ground_row(const core::CameraModel& camera);

/// Classifies the frame into out (resized when needed, no allocation after
/// the first frame). Throws FrameError for a bad frame.
void segment(const YuyvView& frame, const core::CameraModel& camera, const ColorTable& table,
             ClassImage& out);

// --- camera matrix -------------------------------------------------------

/// The camera model as the board's CameraMatrix; horizon rows at the image
/// borders (-1e6 when the whole image looks at the ground, +1e6 when none of
/// it does and the horizon is not a line).
CameraMatrix camera_matrix(const core::CameraModel& camera);

// --- field boundary ------------------------------------------------------

struct BoundaryParams {
  /// Scan columns (pixels apart); at most FieldBoundary::kMaxPoints columns.
  int column_step = 8;
  /// A column has field when its best score (green rows minus non-green rows
  /// from the bottom up, white counts zero) reaches this.
  int min_score = 8;
  /// A field pixel counts as field here only with this chroma (see
  /// chroma()): the grey floor beyond a real carpet is faintly green.
  int min_field_chroma = 16;
  /// A column's field top within this of the fitted edge supports it (px;
  /// a top lies a few rows into the carpet where its edge blurs).
  float fit_tolerance_px = 6.0f;
  /// RANSAC draws per fitted line.
  int fit_iterations = 60;
  /// A second edge line (a field corner) must explain this many more columns.
  int second_line_min_gain = 6;
  /// Columns more than this above the fitted edge are clutter; the boundary
  /// is the convex envelope of the others (px).
  float envelope_above_fit_px = 2.0f;
  /// Fewer columns with field than this: no boundary.
  int min_columns = 3;
};

/// Per scan column the row where the field ends going up; through those the
/// carpet's edge fitted robustly as one straight line or two that meet at a
/// field corner (robots and posts in front of the edge pull single columns
/// down, clutter beyond the carpet that looks like field pushes them up,
/// and neither moves the fit); and the boundary as the convex upper
/// envelope (the field seen from inside is convex) of the columns that are
/// not above that edge. Columns beyond the envelope get v = height.
/// points[i].u is the column's pixel centre.
FieldBoundary find_field_boundary(const ClassImage& image, const YuyvView& frame, const core::CameraModel& camera,
                                  const BoundaryParams& params = {});

/// The boundary's row at pixel column u (linear between scan columns;
/// height when there is no valid boundary).
float boundary_row_at(const FieldBoundary& boundary, float u, int image_height);

// --- line candidates -----------------------------------------------------

struct LineParams {
  int column_step = 4;  // pixels between vertical scans
  int row_step = 4;     // pixels between horizontal scans
  float line_width_mm = 50.0f;
  /// Accepted projected widths, as factors of line_width_mm. Wide on the
  /// upper side because a scan crosses a line obliquely on the ground.
  float min_width_factor = 0.4f;
  float max_width_factor = 2.8f;
  /// Slack in pixels on the run's length (edges blend into the carpet).
  float pixel_slack = 1.5f;
  /// Field must be found within this many pixels beyond each end of the run.
  int max_edge_gap = 3;
  /// Runs longer than this (pixels) are never lines (close robots, goals).
  int max_run_px = 80;
};

/// White runs below the boundary bordered by field on both sides whose width
/// on the ground is that of a line; the run's centre in image and ground
/// coordinates, subsampled evenly to LineCandidates::kMax.
LineCandidates find_line_candidates(const ClassImage& image, const FieldBoundary& boundary,
                                    const core::CameraModel& camera, const LineParams& params = {});

// --- moving-object candidates -------------------------------------------

struct ObjectParams {
  int cell_pairs = 4;  // cell width in pixel pairs (8 px)
  int cell_rows = 8;
  /// A cell is an object cell when at most this share of it is field and
  /// at least min_object_share of it is other or black (pure white cells are
  /// lines; they join nothing).
  float max_field_share = 0.5f;
  float min_object_share = 0.15f;
  /// Object cells with at least this share of black are the ball's: they
  /// form components of their own and merge with no others.
  float min_black_cell_share = 0.05f;
  /// White cells (no more field than max_field_share, too little other
  /// for an object cell) join a component up to this many cells away from
  /// its object cells: a robot's white shell parts, not a whole field line.
  int white_reach_cells = 1;
  /// A white cell at the top of its column whose white goes on for this
  /// many rows above the field boundary (at least min_rise_white_share of
  /// them white) seeds a region: a sunlit post is no line (0: off).
  int white_rise_rows = 16;
  float min_rise_white_share = 0.7f;
  int min_cells = 2;
  /// Components whose boxes come closer than this (cells) are merged (a
  /// robot falls apart into legs, arms and jersey).
  int merge_gap_cells = 1;
  /// Side-by-side fragments with a common bottom row merge when together no
  /// wider than this on the ground (a robot's feet).
  float max_feet_width_mm = 350.0f;
};

/// Non-green, not line-like regions below the field boundary as connected
/// components of a cell grid; the largest MovingObjectCandidates::kMax.
/// Each candidate's ground is its foot pixel projected, with no offset
/// (see MovingObjectCandidate).
MovingObjectCandidates find_moving_objects(const ClassImage& image, const FieldBoundary& boundary,
                                           const core::CameraModel& camera,
                                           const ObjectParams& params = {});

/// Drops line candidates inside a moving-object box (a robot's white shins
/// between green look like a line to the scans), keeping their order.
void remove_lines_in_objects(LineCandidates& lines, const MovingObjectCandidates& objects);

// --- all stages ----------------------------------------------------------

/// Every stage's parameters, as config/preprocessing.yaml holds them (every
/// key optional, the defaults above are the shipped values).
struct PreprocessingParams {
  BoundaryParams boundary;
  LineParams lines;
  ObjectParams objects;

  /// Reads the layout of config/preprocessing.yaml; a value out of its range
  /// or an unknown key is a ConfigError naming file:line: key.
  static PreprocessingParams from_config(const core::ConfigNode& root);
  /// config_dir/preprocessing.yaml.
  static PreprocessingParams load(const std::filesystem::path& config_dir);
};

struct PreprocessingOutput {
  CameraMatrix camera_matrix;
  FieldBoundary boundary;
  LineCandidates lines;
  MovingObjectCandidates objects;
  double segmentation_ms = 0, boundary_ms = 0, lines_ms = 0, objects_ms = 0;
};

/// Runs every stage; keeps the class image between frames.
class Preprocessor {
 public:
  explicit Preprocessor(ColorTable table, PreprocessingParams params = {})
      : table_(std::move(table)), params_(params) {}
  /// The colour table and the parameters from config_dir (color_table.yaml,
  /// preprocessing.yaml); throws core::ConfigError.
  static Preprocessor load(const std::filesystem::path& config_dir);

  /// Throws FrameError for a bad frame (out is then left alone).
  void run(const YuyvView& frame, const core::CameraModel& camera, PreprocessingOutput& out);

  const ClassImage& classes() const { return classes_; }
  const ColorTable& table() const { return table_; }
  const PreprocessingParams& params() const { return params_; }

 private:
  ColorTable table_;
  PreprocessingParams params_;
  ClassImage classes_;
};

}  // namespace slat::perception::preprocessing

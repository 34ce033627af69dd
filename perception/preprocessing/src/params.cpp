// PreprocessingParams from config/preprocessing.yaml.
#include "slat/perception/preprocessing/preprocessing.hpp"

namespace slat::perception::preprocessing {
namespace {

using core::ConfigNode;

template <class T>
void read_positive(const ConfigNode& section, std::string_view key, T& value) {
  value = section.get<T>(key, value, core::positive<T>());
}

template <class T>
void read_in(const ConfigNode& section, std::string_view key, T& value, T lo, T hi) {
  value = section.get<T>(key, value, core::in_closed(lo, hi));
}

void read_boundary(const ConfigNode& n, BoundaryParams& p) {
  read_in(n, "column_step", p.column_step, 2, 64);
  read_positive(n, "min_score", p.min_score);
  read_in(n, "min_field_chroma", p.min_field_chroma, 0, 128);
  read_positive(n, "fit_tolerance_px", p.fit_tolerance_px);
  read_in(n, "fit_iterations", p.fit_iterations, 1, 10000);
  read_in(n, "second_line_min_gain", p.second_line_min_gain, 0, static_cast<int>(FieldBoundary::kMaxPoints));
  p.envelope_above_fit_px = n.get<float>("envelope_above_fit_px", p.envelope_above_fit_px, core::in_closed(0.0f, 100.0f));
  read_in(n, "min_columns", p.min_columns, 2, static_cast<int>(FieldBoundary::kMaxPoints));
}

void read_lines(const ConfigNode& n, LineParams& p) {
  read_in(n, "column_step", p.column_step, 2, 64);
  read_in(n, "row_step", p.row_step, 1, 64);
  read_positive(n, "line_width_mm", p.line_width_mm);
  read_positive(n, "min_width_factor", p.min_width_factor);
  read_positive(n, "max_width_factor", p.max_width_factor);
  if (p.max_width_factor <= p.min_width_factor) {
    n.fail("max_width_factor", "must be above min_width_factor (" + std::to_string(p.min_width_factor) + ")");
  }
  p.pixel_slack = n.get<float>("pixel_slack", p.pixel_slack, core::in_closed(0.0f, 10.0f));
  read_in(n, "max_edge_gap", p.max_edge_gap, 1, 32);
  read_positive(n, "max_run_px", p.max_run_px);
}

void read_objects(const ConfigNode& n, ObjectParams& p) {
  read_in(n, "cell_pairs", p.cell_pairs, 1, 32);
  read_in(n, "cell_rows", p.cell_rows, 2, 64);
  read_in(n, "max_field_share", p.max_field_share, 0.0f, 1.0f);
  read_in(n, "min_object_share", p.min_object_share, 0.0f, 1.0f);
  read_in(n, "min_black_cell_share", p.min_black_cell_share, 0.0f, 1.0f);
  read_in(n, "white_reach_cells", p.white_reach_cells, 0, 16);
  read_in(n, "white_rise_rows", p.white_rise_rows, 0, 480);
  read_in(n, "min_rise_white_share", p.min_rise_white_share, 0.0f, 1.0f);
  read_in(n, "min_cells", p.min_cells, 1, 1000);
  read_in(n, "merge_gap_cells", p.merge_gap_cells, 0, 16);
  read_positive(n, "max_feet_width_mm", p.max_feet_width_mm);
}


}  // namespace

PreprocessingParams PreprocessingParams::from_config(const core::ConfigNode& root) {
  PreprocessingParams p;
  root.read_section("boundary", p.boundary, read_boundary);
  root.read_section("lines", p.lines, read_lines);
  root.read_section("objects", p.objects, read_objects);
  root.check_no_unknown_keys();
  return p;
}

PreprocessingParams PreprocessingParams::load(const std::filesystem::path& config_dir) {
  return from_config(core::load_config(config_dir, "preprocessing.yaml"));
}

Preprocessor Preprocessor::load(const std::filesystem::path& config_dir) {
  return Preprocessor(ColorTable::load(config_dir), PreprocessingParams::load(config_dir));
}

}  // namespace slat::perception::preprocessing

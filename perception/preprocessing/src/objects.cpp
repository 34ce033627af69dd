#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <cmath>

namespace slat::perception::preprocessing {

namespace {

struct CellGrid {
  int cols = 0, rows = 0;
  int cell_pairs = 0, cell_rows = 0;
  std::vector<std::uint8_t> object;  // 1: object cell
  std::vector<std::uint16_t> white, black, other, samples;
  std::size_t index(int c, int r) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
  }
};

/// Counts classes on every second row of each cell below the boundary and
/// marks the cells that are neither field nor line.
CellGrid classify_cells(const ClassImage& img, const FieldBoundary& boundary, const ObjectParams& p) {
  CellGrid g;
  g.cell_pairs = std::max(1, p.cell_pairs);
  g.cell_rows = std::max(2, p.cell_rows);
  g.cols = img.width / g.cell_pairs;
  g.rows = img.height / g.cell_rows;
  const std::size_t n = static_cast<std::size_t>(g.cols) * static_cast<std::size_t>(g.rows);
  g.object.assign(n, 0);
  g.white.assign(n, 0);
  g.black.assign(n, 0);
  g.other.assign(n, 0);
  g.samples.assign(n, 0);
  for (int c = 0; c < g.cols; ++c) {
    const float u = static_cast<float>(2 * c * g.cell_pairs + g.cell_pairs);  // cell centre
    const float top = boundary_row_at(boundary, u, img.height);
    for (int r = 0; r < g.rows; ++r) {
      const int row0 = r * g.cell_rows;
      if (static_cast<float>(row0) + 0.5f * static_cast<float>(g.cell_rows) < top ||
          row0 < img.first_ground_row) {
        continue;
      }
      const std::size_t i = g.index(c, r);
      int field = 0;
      // Only the part below the boundary counts: the carpet's edge runs
      // through the first cells and must not make them objects.
      const int first = std::max(row0, static_cast<int>(std::ceil(top)));
      for (int row = first; row < row0 + g.cell_rows; row += 2) {
        const ColorClass* line = img.row_ptr(row) + c * g.cell_pairs;
        for (int k = 0; k < g.cell_pairs; ++k) {
          switch (line[k]) {
            case ColorClass::field: ++field; break;
            case ColorClass::white: ++g.white[i]; break;
            case ColorClass::black: ++g.black[i]; break;
            case ColorClass::other: ++g.other[i]; break;
          }
        }
      }
      const int total = field + g.white[i] + g.black[i] + g.other[i];
      if (total == 0) continue;
      g.samples[i] = static_cast<std::uint16_t>(total);
      const float field_share = static_cast<float>(field) / static_cast<float>(total);
      const float object_share =
          static_cast<float>(g.black[i] + g.other[i]) / static_cast<float>(total);
      g.object[i] = field_share <= p.max_field_share && object_share >= p.min_object_share ? 1 : 0;
    }
  }
  return g;
}

struct Component {
  int c0, r0, c1, r1;  // cells, inclusive
  int cells = 0;
  int white = 0, black = 0, samples = 0;
  int bottom_c0 = 0, bottom_c1 = 0;  // the cells of the lowest row
};

std::vector<Component> connected_components(CellGrid& g) {
  std::vector<Component> out;
  std::vector<int> stack;
  for (int r0 = 0; r0 < g.rows; ++r0) {
    for (int c0 = 0; c0 < g.cols; ++c0) {
      if (g.object[g.index(c0, r0)] != 1) continue;
      Component comp{c0, r0, c0, r0};
      comp.bottom_c0 = c0;
      comp.bottom_c1 = c0;
      stack.assign(1, static_cast<int>(g.index(c0, r0)));
      g.object[g.index(c0, r0)] = 2;
      while (!stack.empty()) {
        const int i = stack.back();
        stack.pop_back();
        const int c = i % g.cols;
        const int r = i / g.cols;
        const auto ui = static_cast<std::size_t>(i);
        ++comp.cells;
        comp.white += g.white[ui];
        comp.black += g.black[ui];
        comp.samples += g.samples[ui];
        comp.c0 = std::min(comp.c0, c);
        comp.c1 = std::max(comp.c1, c);
        comp.r0 = std::min(comp.r0, r);
        if (r > comp.r1) {
          comp.r1 = r;
          comp.bottom_c0 = comp.bottom_c1 = c;
        } else if (r == comp.r1) {
          comp.bottom_c0 = std::min(comp.bottom_c0, c);
          comp.bottom_c1 = std::max(comp.bottom_c1, c);
        }
        // 8-connected: a robot's diagonal limbs stay one component.
        for (int dr = -1; dr <= 1; ++dr) {
          for (int dc = -1; dc <= 1; ++dc) {
            const int nc = c + dc;
            const int nr = r + dr;
            if (nc < 0 || nr < 0 || nc >= g.cols || nr >= g.rows) continue;
            const std::size_t j = g.index(nc, nr);
            if (g.object[j] == 1) {
              g.object[j] = 2;
              stack.push_back(static_cast<int>(j));
            }
          }
        }
      }
      out.push_back(comp);
    }
  }
  return out;
}

/// Fragments of one robot are stacked (feet, legs, jersey, head): they share
/// columns and leave at most a small vertical gap. Side-by-side blobs (balls
/// next to each other, a robot next to a post) stay apart.
bool near(const Component& a, const Component& b, int gap) {
  const int overlap = std::min(a.c1, b.c1) - std::max(a.c0, b.c0) + 1;
  const int narrower = std::min(a.c1 - a.c0, b.c1 - b.c0) + 1;
  return 2 * overlap >= narrower && a.r0 <= b.r1 + gap + 1 && b.r0 <= a.r1 + gap + 1;
}

void absorb(Component& a, const Component& b) {
  if (b.r1 > a.r1) {
    a.bottom_c0 = b.bottom_c0;
    a.bottom_c1 = b.bottom_c1;
  } else if (b.r1 == a.r1) {
    a.bottom_c0 = std::min(a.bottom_c0, b.bottom_c0);
    a.bottom_c1 = std::max(a.bottom_c1, b.bottom_c1);
  }
  a.c0 = std::min(a.c0, b.c0);
  a.c1 = std::max(a.c1, b.c1);
  a.r0 = std::min(a.r0, b.r0);
  a.r1 = std::max(a.r1, b.r1);
  a.cells += b.cells;
  a.white += b.white;
  a.black += b.black;
  a.samples += b.samples;
}

/// Merges fragments whose boxes come within gap cells, until none do.
void merge_fragments(std::vector<Component>& comps, int gap) {
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < comps.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < comps.size(); ++j) {
        if (near(comps[i], comps[j], gap)) {
          absorb(comps[i], comps[j]);
          comps.erase(comps.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
    }
  }
}

/// The lowest non-field row under the component's bottom cells. White cells
/// make no component (lines are white), so a robot's white shins hang below
/// its grey knees: follow non-field pixels down, at most the component's
/// height again.
int foot_row(const ClassImage& img, const CellGrid& g, const Component& comp) {
  const int row_begin = comp.r1 * g.cell_rows;
  const int reach = std::max(2, comp.r1 - comp.r0 + 1) * g.cell_rows;
  const int row_end = std::min(img.height, row_begin + reach);
  int foot = row_begin + g.cell_rows - 1;
  for (int pair = comp.bottom_c0 * g.cell_pairs; pair < (comp.bottom_c1 + 1) * g.cell_pairs; ++pair) {
    int field_run = 0;
    for (int row = row_begin; row < row_end; ++row) {
      if (img.at(pair, row) == ColorClass::field) {
        if (++field_run >= 2) break;
      } else {
        field_run = 0;
        foot = std::max(foot, row);
      }
    }
  }
  return std::min(foot, img.height - 1);
}

MovingObjectCandidate to_candidate(const ClassImage& img, const CellGrid& g, const Component& comp,
                                   const FieldBoundary& boundary, const core::CameraModel& camera,
                                   const ObjectParams& p) {
  MovingObjectCandidate m;
  m.u0 = static_cast<std::uint16_t>(2 * comp.c0 * g.cell_pairs);
  m.u1 = static_cast<std::uint16_t>(2 * (comp.c1 + 1) * g.cell_pairs - 1);
  m.v0 = static_cast<std::uint16_t>(comp.r0 * g.cell_rows);
  const int foot = foot_row(img, g, comp);
  m.v1 = static_cast<std::uint16_t>(foot);
  m.foot = {static_cast<float>(g.cell_pairs * (comp.bottom_c0 + comp.bottom_c1 + 1)) - 0.5f,
            static_cast<float>(foot)};
  if (const auto ground = camera.pixel_to_ground(m.foot.u, m.foot.v + 0.5f)) {
    const double d = ground->norm();
    const double k = d > 1.0 ? (d + static_cast<double>(p.foot_to_centre_mm)) / d : 1.0;
    m.ground = RobotPoint{ground->x * k, ground->y * k};
    m.ground_valid = 1;
  }
  // Cuts the boundary when its top cell row is the first one under it.
  const float top_u = 0.5f * static_cast<float>(m.u0 + m.u1);
  m.cuts_boundary =
      static_cast<float>(m.v0) <= boundary_row_at(boundary, top_u, img.height) +
                                       static_cast<float>(g.cell_rows)
          ? 1
          : 0;
  const int pixels_per_sample = 2 * 2;  // pairs, every second row
  m.pixel_count = static_cast<std::uint32_t>(comp.samples * pixels_per_sample);
  m.white_share = static_cast<float>(comp.white) / static_cast<float>(std::max(1, comp.samples));
  m.black_share = static_cast<float>(comp.black) / static_cast<float>(std::max(1, comp.samples));
  return m;
}

}  // namespace

MovingObjectCandidates find_moving_objects(const ClassImage& image, const FieldBoundary& boundary,
                                           const core::CameraModel& camera,
                                           const ObjectParams& params) {
  MovingObjectCandidates out;
  if (boundary.valid == 0) return out;
  CellGrid grid = classify_cells(image, boundary, params);
  std::vector<Component> comps = connected_components(grid);
  merge_fragments(comps, params.merge_gap_cells);
  std::erase_if(comps, [&](const Component& c) { return c.cells < params.min_cells; });
  std::sort(comps.begin(), comps.end(),
            [](const Component& a, const Component& b) { return a.samples > b.samples; });
  const std::size_t keep = std::min(comps.size(), MovingObjectCandidates::kMax);
  for (std::size_t i = 0; i < keep; ++i) {
    out.candidates[i] = to_candidate(image, grid, comps[i], boundary, camera, params);
  }
  out.count = static_cast<std::uint32_t>(keep);
  return out;
}

}  // namespace slat::perception::preprocessing

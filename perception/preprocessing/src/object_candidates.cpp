// Moving-object candidates: non-green, not line-like regions below the field
// boundary, as connected components of a grid of classified cells.
#include "slat/perception/preprocessing/preprocessing.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace slat::perception::preprocessing {

namespace {

/// What a cell holds: the ball's black patches are kept apart from other
/// objects so that a ball at a robot's feet does not become its feet.
enum CellKind : std::uint8_t { kNone = 0, kObject = 1, kBlack = 2, kWhite = 3 };
constexpr std::uint8_t kVisited = 4;

struct CellGrid {
  int cols = 0, rows = 0;
  int cell_pairs = 0, cell_rows = 0;
  std::vector<std::uint8_t> object;  // CellKind, then kVisited added by the flood fill
  std::vector<std::uint16_t> white, black, other, samples;
  std::size_t index(int c, int r) const {
    return static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(c);
  }
};

/// The ball's white patches make white cells, or object cells with little
/// black where they blend with the carpet at its rim: such cells next to
/// black ones are the ball's too.
void claim_ball_edges(CellGrid& g) {
  std::vector<std::size_t> claimed;
  for (int r = 0; r < g.rows; ++r) {
    for (int c = 0; c < g.cols; ++c) {
      const std::size_t i = g.index(c, r);
      const bool whitish = g.object[i] == kWhite || (g.object[i] == kObject && g.white[i] >= g.other[i]);
      if (!whitish) continue;
      bool next_to_black = false;
      for (int dr = -1; dr <= 1 && !next_to_black; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) {
          const int nc = c + dc, nr = r + dr;
          if (nc >= 0 && nr >= 0 && nc < g.cols && nr < g.rows && g.object[g.index(nc, nr)] == kBlack) {
            next_to_black = true;
            break;
          }
        }
      }
      if (next_to_black) claimed.push_back(i);
    }
  }
  for (const std::size_t i : claimed) g.object[i] = kBlack;
}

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
      if (field_share <= p.max_field_share && object_share >= p.min_object_share) {
        const float black_share = static_cast<float>(g.black[i]) / static_cast<float>(total);
        g.object[i] = black_share >= p.min_black_cell_share ? kBlack : kObject;
      } else if (field_share <= p.max_field_share) {
        g.object[i] = kWhite;
      }
    }
  }
  claim_ball_edges(g);
  return g;
}

/// A white cell at the top of its column whose white goes on above the
/// field boundary is no line (lines lie on the field): it is a goal post or
/// a robot's white shell standing up out of the field. White cells seed no
/// region, so a sunlit post would otherwise never become a candidate.
void seed_white_rising_above_the_field(const ClassImage& img, const FieldBoundary& boundary, const ObjectParams& p,
                                       CellGrid& g) {
  if (p.white_rise_rows <= 0) return;
  for (int c = 0; c < g.cols; ++c) {
    int r = 0;
    while (r < g.rows && g.samples[g.index(c, r)] == 0) ++r;
    if (r == g.rows || g.object[g.index(c, r)] != kWhite) continue;
    const float u = static_cast<float>(2 * c * g.cell_pairs + g.cell_pairs);
    const int top = static_cast<int>(std::ceil(boundary_row_at(boundary, u, img.height)));
    int white = 0, seen = 0;
    for (int row = std::max(img.first_ground_row, top - p.white_rise_rows); row < top; ++row) {
      const ColorClass* line = img.row_ptr(row) + c * g.cell_pairs;
      for (int k = 0; k < g.cell_pairs; ++k) {
        ++seen;
        white += line[k] == ColorClass::white ? 1 : 0;
      }
    }
    // Half the rise at least in view (rows above the horizon are not classified).
    if (2 * seen >= p.white_rise_rows * g.cell_pairs && static_cast<float>(white) >= p.min_rise_white_share * static_cast<float>(seen)) {
      g.object[g.index(c, r)] = kObject;
    }
  }
}

struct Component {
  int c0, r0, c1, r1;  // cells, inclusive
  std::uint8_t kind = kObject;
  int cells = 0;
  int white = 0, black = 0, samples = 0;
  int bottom_r = 0;                  // the lowest row (= r1)
  int bottom_c0 = 0, bottom_c1 = 0;  // its cells
};

/// Components of object cells (8-connected), each of one kind. Components
/// of non-black object cells also take in white cells up to white_reach
/// cells away from their object cells: a robot's white shell parts (shins,
/// soles, lit faces) belong to it, while a field line it stands on joins it
/// only that far.
std::vector<Component> connected_components(CellGrid& g, int white_reach) {
  struct Step {
    int cell;
    int white_steps;  // consecutive white cells up to this one
  };
  std::vector<Component> out;
  std::vector<Step> stack;
  for (int r0 = 0; r0 < g.rows; ++r0) {
    for (int c0 = 0; c0 < g.cols; ++c0) {
      const std::uint8_t kind = g.object[g.index(c0, r0)];
      if (kind != kObject && kind != kBlack) continue;
      Component comp{c0, r0, c0, r0};
      comp.kind = kind;
      comp.bottom_r = r0;
      comp.bottom_c0 = c0;
      comp.bottom_c1 = c0;
      stack.assign(1, Step{static_cast<int>(g.index(c0, r0)), 0});
      g.object[g.index(c0, r0)] = kind | kVisited;
      while (!stack.empty()) {
        const Step step = stack.back();
        stack.pop_back();
        const int i = step.cell;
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
        comp.r1 = std::max(comp.r1, r);
        if (r > comp.bottom_r) {
          comp.bottom_r = r;
          comp.bottom_c0 = comp.bottom_c1 = c;
        } else if (r == comp.bottom_r) {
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
            if (g.object[j] == kind) {
              g.object[j] = kind | kVisited;
              stack.push_back({static_cast<int>(j), 0});
            } else if (g.object[j] == kWhite && kind == kObject && step.white_steps < white_reach) {
              g.object[j] = kWhite | kVisited;
              stack.push_back({static_cast<int>(j), step.white_steps + 1});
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
bool stacked(const Component& a, const Component& b, int gap) {
  const int overlap = std::min(a.c1, b.c1) - std::max(a.c0, b.c0) + 1;
  const int narrower = std::min(a.c1 - a.c0, b.c1 - b.c0) + 1;
  return 2 * overlap >= narrower && a.r0 <= b.r1 + gap + 1 && b.r0 <= a.r1 + gap + 1;
}

/// A robot's two feet (all that shows of it below the field boundary when
/// it stands at the edge) are side by side with the same bottom row.
bool feet_pair(const Component& a, const Component& b, int gap) {
  return std::abs(a.bottom_r - b.bottom_r) <= 1 && a.c0 <= b.c1 + gap + 1 && b.c0 <= a.c1 + gap + 1;
}

void absorb(Component& a, const Component& b) {
  if (b.bottom_r > a.bottom_r) {
    a.bottom_r = b.bottom_r;
    a.bottom_c0 = b.bottom_c0;
    a.bottom_c1 = b.bottom_c1;
  } else if (b.bottom_r == a.bottom_r) {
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

/// The ground width (mm) of cell columns c0..c1 at the bottom of cell row r1.
double ground_width_mm(const CellGrid& g, const core::CameraModel& camera, int c0, int c1, int r1) {
  const float v = static_cast<float>((r1 + 1) * g.cell_rows) - 0.5f;
  const auto a = camera.pixel_to_ground(static_cast<float>(2 * c0 * g.cell_pairs), v);
  const auto b = camera.pixel_to_ground(static_cast<float>(2 * (c1 + 1) * g.cell_pairs), v);
  if (!a || !b) return 1e9;
  return (*b - *a).norm();
}

/// Merges fragments of one object until none are left: stacked ones whose
/// boxes come within gap cells, and side-by-side ones with a common bottom
/// row that together are no wider than a robot. The ball's black cells and
/// other objects never merge.
void merge_fragments(std::vector<Component>& comps, const CellGrid& g, const core::CameraModel& camera,
                     const ObjectParams& p) {
  const int gap = p.merge_gap_cells;
  const auto belong = [&](const Component& a, const Component& b) {
    if (a.kind != b.kind) return false;
    if (stacked(a, b, gap)) return true;
    return feet_pair(a, b, gap) &&
           ground_width_mm(g, camera, std::min(a.c0, b.c0), std::max(a.c1, b.c1), std::max(a.bottom_r, b.bottom_r)) <=
               static_cast<double>(p.max_feet_width_mm);
  };
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < comps.size() && !merged; ++i) {
      for (std::size_t j = i + 1; j < comps.size(); ++j) {
        if (belong(comps[i], comps[j])) {
          absorb(comps[i], comps[j]);
          comps.erase(comps.begin() + static_cast<std::ptrdiff_t>(j));
          merged = true;
          break;
        }
      }
    }
  }
}

/// The row where the object meets the carpet, from its lowest cells down:
/// the last non-field pixel of each column, following non-field pixels below
/// the cells (at most the component's height again), so that a robot's white
/// shins and soles count, but not through a ball at its feet (black). The
/// pixels, not the cell's last row: a cell is 8 rows, which at 6 m is 300 mm
/// of range.
int foot_row(const ClassImage& img, const CellGrid& g, const Component& comp) {
  const int row_begin = comp.bottom_r * g.cell_rows;
  const int cell_end = std::min(img.height, row_begin + g.cell_rows);
  const int reach = std::max(2, comp.bottom_r - comp.r0 + 1) * g.cell_rows;
  const int row_end = std::min(img.height, row_begin + reach);
  int foot = row_begin;  // the bottom cells hold some of the object
  for (int pair = comp.bottom_c0 * g.cell_pairs; pair < (comp.bottom_c1 + 1) * g.cell_pairs; ++pair) {
    bool met = false;  // a column of carpet (between the legs) looks no further than its cell
    int field_run = 0;
    for (int row = row_begin; row < (met ? row_end : cell_end); ++row) {
      const ColorClass c = img.at(pair, row);
      // A ball at the feet is black-patched; the feet are not.
      if (c == ColorClass::black && comp.kind != kBlack) break;
      if (c == ColorClass::field) {
        if (met && ++field_run >= 2) break;
      } else {
        met = true;
        field_run = 0;
        foot = std::max(foot, row);
      }
    }
  }
  return std::min(foot, img.height - 1);
}

MovingObjectCandidate to_candidate(const ClassImage& img, const CellGrid& g, const Component& comp,
                                   const FieldBoundary& boundary, const core::CameraModel& camera) {
  MovingObjectCandidate m;
  m.u0 = static_cast<std::uint16_t>(2 * comp.c0 * g.cell_pairs);
  m.u1 = static_cast<std::uint16_t>(2 * (comp.c1 + 1) * g.cell_pairs - 1);
  m.v0 = static_cast<std::uint16_t>(comp.r0 * g.cell_rows);
  const int foot = foot_row(img, g, comp);
  m.v1 = static_cast<std::uint16_t>(foot);
  m.foot = {static_cast<float>(g.cell_pairs * (comp.bottom_c0 + comp.bottom_c1 + 1)) - 0.5f,
            static_cast<float>(foot)};
  // The foot pixel's lower edge, projected as it is (see MovingObjectCandidate).
  if (const auto ground = camera.pixel_to_ground(m.foot.u, m.foot.v + 0.5f)) {
    m.ground = *ground;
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
  seed_white_rising_above_the_field(image, boundary, params, grid);
  std::vector<Component> comps = connected_components(grid, params.white_reach_cells);
  merge_fragments(comps, grid, camera, params);
  std::erase_if(comps, [&](const Component& c) { return c.cells < params.min_cells; });
  std::sort(comps.begin(), comps.end(),
            [](const Component& a, const Component& b) { return a.samples > b.samples; });
  const std::size_t keep = std::min(comps.size(), MovingObjectCandidates::kMax);
  for (std::size_t i = 0; i < keep; ++i) {
    out.candidates[i] = to_candidate(image, grid, comps[i], boundary, camera);
  }
  out.count = static_cast<std::uint32_t>(keep);
  return out;
}

}  // namespace slat::perception::preprocessing

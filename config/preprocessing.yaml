# Image preprocessing (perception/preprocessing): field boundary, field-line
# candidates (c_SO) and moving-object candidates (c_MO), the keyframe gate's
# inputs. Read by slat::perception::preprocessing::PreprocessingParams
# (preprocessing.hpp documents every key); every key is optional, a value out
# of range or an unknown key is an error. Pixels of a 640x480 frame; a pixel
# pair is two pixels of a row (one colour class, as YUYV shares U and V).

boundary:
  column_step: 8          # px between scan columns (at most 80 columns)
  min_score: 8            # a column has field when green rows - non-green rows reach this
  min_field_chroma: 16    # field pixels fainter than this count as non-field here (the colour table's
                          #   field starts at 10 so that lines' blended edges stay field; the grey floor
                          #   beyond the real carpet is 11-14, the carpet 17-22 at its 5th percentile)
  fit_tolerance_px: 6     # a column's field top this close to the fitted edge line supports it
  fit_iterations: 60      # RANSAC draws per edge line
  second_line_min_gain: 6 # a second edge line (a field corner) must explain this many more columns
  envelope_above_fit_px: 2  # columns further above the fitted edge are clutter; the boundary is the
                            #   convex envelope of the rest (it bridges what robots in front hide)
  min_columns: 3          # fewer columns with field: no boundary

lines:
  column_step: 4          # px between vertical scans
  row_step: 4             # px between horizontal scans
  line_width_mm: 50
  min_width_factor: 0.4   # accepted width on the ground: [min, max] x line_width_mm
  max_width_factor: 2.8   #   (wide above: a scan crosses a line obliquely)
  pixel_slack: 1.5        # px of tolerance on a run's length (edges blend)
  max_edge_gap: 3         # field within this many px beyond both ends of a run
  max_run_px: 80          # longer runs are never lines (close robots, goals)

objects:
  cell_pairs: 4           # cell width in pixel pairs (8 px)
  cell_rows: 8
  max_field_share: 0.5    # an object cell has at most this share of field
  min_object_share: 0.15  #   and at least this of other or black
  min_black_cell_share: 0.05  # object cells with this much black are the ball's
  white_reach_cells: 1    # white cells join a component this far from its object cells
  white_rise_rows: 16     # a white cell whose white goes on this far above the boundary seeds a region (a post; 0: off)
  min_rise_white_share: 0.7
  min_cells: 2            # smaller components are dropped
  merge_gap_cells: 1      # stacked fragments this close merge (legs, jersey, head)
  max_feet_width_mm: 350  # side-by-side fragments merge when no wider together (two feet)

# Object detection (perception/detection): parameters of each detector.
# Read by slat::perception::detection::DetectionParams (params.hpp, which
# documents every key); every key is optional, unknown keys are an error.
# Lengths in mm, angles in rad, pixels of a 640x480 frame.

color:                      # single-pixel tests when verifying in the image
  white_y_min: 165
  white_chroma_max: 24      # |U-128| and |V-128|
  black_y_max: 70
  black_chroma_max: 30
  field_u_max: 120          # carpet green: U and V below these
  field_v_max: 127

lines:                      # Hough on the candidates' ground points (thesis 3.2.3)
  hough_theta_step_rad: 0.0349   # 2 degrees
  hough_rho_step_mm: 40
  max_range_mm: 7000
  min_support: 8
  inlier_base_mm: 40        # tolerance = base + per_mm2 * r^2
  inlier_per_mm2: 4.0e-6
  max_gap_base_mm: 250      # split at gaps wider than base + per_mm * r
  max_gap_per_mm: 0.1
  min_length_mm: 300
  merge_angle_rad: 0.087
  merge_distance_mm: 120
  max_lines: 12

circle:                     # RANSAC with the known radius
  radius_mm: 750            # field.yaml centre_circle.diameter / 2
  iterations: 120
  min_support: 10
  inlier_base_mm: 40
  inlier_per_mm2: 4.0e-6
  min_coverage_rad: 1.4     # longest arc of occupied bins (~80 degrees)
  coverage_bin_rad: 0.1745
  long_line_mm: 1100        # points of longer lines support no circle, but for runs of them that bend like it
  run_gap_spacings: 8       # ... judged in runs of a line's points split at gaps this many times their spacing
  run_gap_min_mm: 150       #   and at least this (a Hough line may join an arc and another line's end)
  max_range_mm: 6000
  seed: 7

corners:
  max_angle_error_rad: 0.26
  end_tolerance_mm: 250
  max_extension_mm: 400

penalty_mark:
  size_mm: 100
  min_distance_to_line_mm: 250
  min_white_share: 0.35
  max_ring_white_share: 0.06   # the ring around a cross is carpet (0.12 let pieces of lines pass)
  min_ring_field_share: 0.75  # the ring around the mark is carpet
  max_black_share: 0.01       # of the outer box: black that is not carpet, a ball's patches (0.03 with the shadows counted let a real ball pass)
  max_range_mm: 5000

goal_post:
  diameter_mm: 100
  min_width_ratio: 0.5
  max_width_ratio: 2.5
  max_column_width_ratio: 1.6  # a post is a narrow white column up to the goal's height: no wall or window behind
  min_white_share: 0.3
  max_range_mm: 6000        # farther foot points are too imprecise
  min_rise_mm: 680         # unbroken white column from the foot this high (robots: 575)
  max_field_gap_mm: 100    # field green this near in front of the foot: a post stands on the carpet
  white_y_min: 175
  edge_probe_px: 4         # a post at the carpet's far edge (no candidate holds it) is white this far above the boundary
  edge_window_px: 30       # and its white runs are looked for this far above that
  edge_candidate_gap_px: 8  # not above a candidate whose top is this near the boundary: what rises there is its own
  edge_foot_px: 12          # its foot is this near the boundary (real images: up to 11 px, a goal's base frame)
  edge_min_rise_mm: 600     # its rise (the hall's goal is about 690 mm high)
  edge_white_y_min: 140    # in a hall's shade (real images: 125-200); the sim's grey walls are white at 140

robots:
  height_mm: 575
  min_height_ratio: 0.55
  max_height_ratio: 1.5
  min_width_mm: 100
  max_width_mm: 650
  split_width_mm: 250       # a region wider than this may hold robots one behind another (a NAO: ~300)
  on_marking_mm: 45         # feet standing on a line: pixels this near a marking's middle are the line
  shell_y_min: 140          # the shell: Y at least this, chroma <= color.white_chroma_max,
  min_shell_share: 0.3      #   this share of the box (in the image; shaded faces included)
  min_white_share: 0.15     # without an image: the candidate's white share instead
  max_black_share: 0.35
  min_score: 0.5
  min_green_below: 0.3      # carpet share just below the box (feet on the field)
  max_range_mm: 7000
  foot_offset_mm: 115       # foot point (the nearest edge of the feet) to the robot's centre: measured on renders, -65 mm range error at 1-4 m with 50
  jerseys:                  # [U, V] of team 1, team 2, ... (sim: blue, red)
    - [188, 100]
    - [104, 216]
  jersey_chroma_tolerance: 28
  min_jersey_share: 0.02

ball:
  radius_mm: 50
  min_radius_ratio: 0.6
  max_radius_ratio: 1.6
  min_black_share: 0.08
  min_white_share: 0.25
  max_range_mm: 6000
  box_fit_log_ratio: 0.15    # a box this close to a ball's size and shape gives the centre; else its black patches
  max_search_ratio: 3.0      # a box up to this many times a ball's size may hold one beside something else
  # The ball's look in the image (a disk of 0.9 radii; replaces the candidate's shares when the image is there):
  # little carpet, and among the neutral pixels that are not carpet, white and black by their Y against the
  # disk's brightest tenth. A real ball's white is warm and grey, its patches grey in sunlight (Y ~100 beside 230).
  image_white_y_min: 130     # the brightest tenth at least this
  image_chroma_max: 32       # |U-128| and |V-128| of a ball's pixels
  image_white_of_bright: 0.8
  image_black_of_bright: 0.55
  min_image_white_share: 0.12
  min_image_black_share: 0.06
  max_image_field_share: 0.45
  min_carpet_below_share: 0.2  # of the band just below the ball (the ground in front of it): it lies on the carpet

# sigma_range = range_base_mm + range_per_mm2 * r^2; sigma_bearing = bearing_base_rad + pixel_sigma_px / fx
line_noise:     {range_base_mm: 40, range_per_mm2: 8.0e-6, bearing_base_rad: 0.02, pixel_sigma_px: 2.0}
landmark_noise: {range_base_mm: 40, range_per_mm2: 8.0e-6, bearing_base_rad: 0.02, pixel_sigma_px: 2.0}
robot_noise:    {range_base_mm: 80, range_per_mm2: 1.2e-5, bearing_base_rad: 0.03, pixel_sigma_px: 4.0}
ball_noise:     {range_base_mm: 40, range_per_mm2: 1.0e-5, bearing_base_rad: 0.02, pixel_sigma_px: 2.0}

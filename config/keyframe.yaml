# The keyframe gate of slat-perception (perception/keyframe/, thesis ch. 3.3-4).
# Units: mm, mm/s, rad. Defaults are the thesis's values where it gives them.
method: entropy          # entropy (the thesis's gate), or a baseline: histogram, orb, fixed_rate

entropy:
  threshold: 0.6         # tau (e_t > tau: keyframe), or "adaptive" for tau_a of eq. 5.1
  adaptive:              # tau_a: without / with moving-object candidates in the frame
    without_moving: 0.6
    with_moving: 0.8
  predicted_range_mm: 900  # PR: how far a candidate may move in the horizon dt = PR / v_max
  max_speed_mm_s: 300      # v_max of a walking robot (thesis §4.2.1)
  epsilon: 0.05            # candidates with p(u) <= epsilon merge into the background (§4.2.2)
  c: 0.02                  # 1/mm in S = exp(-c E) (eq. 4.8), E the ICP mean absolute error
  min_line_points: 3       # fewer line points count as none
  max_line_range_mm: 3500  # our addition: line points further away are left out of both frames (0: none, the thesis)
  symmetric_error: true    # our addition: E over both directions (keyframe's points against the current's too); false: the thesis's one-way E
  stationary_term_alone: false  # our addition: with moving candidates in view, H_SO above tau alone makes a keyframe too (false: eq. 3.1's mean only; see params.hpp for what it measured)
  max_frames_between: 0    # our addition: a keyframe at the latest after this many frames (0: off, the thesis's gate)
  min_frames_between: 0    # our addition: no keyframe sooner than this many frames after the last (0 or 1: off, the thesis's gate)
  max_walk_between_mm: 0   # our addition: ... once walked this far since the last one (0: off)
  max_turn_between_rad: 0  # our addition: ... or turned this much (0: off)
  icp:
    max_iterations: 20
    max_correspondence_mm: 500
    converged_mm: 0.5
    downsample_cell_mm: 50  # the current frame: one line point per 50 mm cell
  still:                    # below both since the keyframe: lambda = 0
    translation_mm: 1
    rotation_rad: 0.001

histogram:
  threshold_bits: 0.05   # |H(frame) - H(keyframe)| of the grey histograms

orb:
  features: 500
  min_tracked_share: 0.9  # ORB-SLAM: a keyframe when fewer of its features are tracked
  max_frames: 30          # or after this many frames
  max_hamming_distance: 64
  ratio: 0.8

fixed_rate:
  every: 4

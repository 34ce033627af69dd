# Localization and tracking (MR-SLAT, perception/localization) and the ball
# tracker. Every key is optional; these are the defaults. mm, rad, s.

odometry:                     # noise of the odometry motion model: variances grow with the motion, not the steps
  # The random part: the systematic part is the calibration below (4 % of
  # each 50 mm step, independent from step to step, is 0.28 sqrt(mm)).
  translation_per_sqrt_mm: 0.35   # sigma of x and y: 0.35 sqrt(mm walked), 11 mm after 1 m
  rotation_per_sqrt_rad: 0.03     # sigma of theta: 0.03 sqrt(rad turned), 0.053 rad after a half turn
  rotation_per_sqrt_mm: 0.0003    # and 0.0003 sqrt(mm walked), 0.0095 rad after 1 m
  translation_per_second_mm: 1    # per sqrt(s), walking or not (a standing robot's odometry is exact)
  rotation_per_second_rad: 0.001  # per sqrt(s)
  calibration:                    # the own walk's systematic error, estimated in the filter's state from the keyframes
    enabled: true
    scale_sigma: 0.1              # prior sigma of the forward, lateral and turn scales (true = odometry x (1 + scale))
    drift_sigma_rad_per_m: 0.1    # prior sigma of the heading drift while walking
    change_per_sqrt_s: 0.002      # random walk of the scales (and of the drift, rad/m) per sqrt(s)

teammates:
  walk_sigma_mm_per_sqrt_s: 60      # random walk between their messages
  turn_sigma_rad_per_sqrt_s: 0.05
  max_reported_sigma_mm: 1000       # a teammate enters (or is re-anchored) once its own pose is this good
  reanchor_mahalanobis: 30          # its reported pose this far from ours: it was moved
  lost_message_sigma_mm: 150        # per lost message

moving_objects:               # opponents and unknown robots: an IMM of constant velocity (in the EKF) + standing
  accel_sigma_mm_s2: 80       # the walking model's white acceleration (continuous: the velocity's sigma grows this much in 1 s)
  stationary_sigma_mm_per_sqrt_s: 15  # the standing model's position jitter
  switch_rate_per_s: 0.5      # model changes per second (the IMM's Markov switch)
  initial_moving_probability: 0.5
  initial_velocity_sigma_mm_s: 250
  min_model_probability: 0.02

tracks:                       # log-odds track management
  log_odds_initial: 0.6
  log_odds_hit: 0.8
  log_odds_miss: 0.5
  log_odds_max: 4.0
  removal_time_s: 1.0         # below zero this long: marginalised out
  forget_after_s: 4.0         # seen by no one this long: marginalised out
  duplicate_after_s: 1.0      # not seen this long and within the gate of a track seen since: a duplicate
  report_min_log_odds: 0.0    # less likely to exist than this: kept, not reported
  max_position_sigma_mm: 1500 # lost: marginalised out
  max_tracks: 10
  new_track_min_distance_mm: 500  # no new track this close to an existing one
  clutter:                    # robot detections here are the goal (post, net) or beyond the field
    post_radius_mm: 400
    behind_goal_line_mm: 0    # inside a goal
    beyond_field_mm: 400
  occluder_half_width_mm: 200 # a robot hides a track behind it within both half widths of its bearing
  occlusion_min_depth_mm: 200 # and this much farther: not a duplicate of the one in front
  view_half_angle_rad: 0.5    # the camera's view when the caller gives none
  view_max_range_mm: 4500

association:                  # data association and multiple hypothesis tracking
  gate: 9.21                  # T, squared Mahalanobis (chi-square 2 dof, 99%)
  line_gate: 9.21
  corner_direction_tolerance_rad: 0.6
  line_angle_tolerance_rad: 0.35
  line_end_margin_mm: 300
  min_range_mm: 150
  min_line_length_mm: 300
  line_point_noise:           # a detected line's end points
    range_base_mm: 40
    range_per_mm2: 0.000008
    bearing_rad: 0.025
  camera_error:               # the camera's orientation error (sway, joint play) is one error for a whole frame
    correlation_s: 0.3        # and changes slowly (first-order Gauss-Markov, this time constant; 0: not modelled):
                              # its part of a measurement's noise counts (1 + rho) / (1 - rho) times, rho =
                              # exp(-dt / correlation_s), dt since the observer's previous keyframe (a teammate's:
                              # its previous message). Landmarks, lines and robots; the ball tracker's are as they were.
    yaw_sigma_rad: 0.005      # its part of a bearing's variance: yaw^2
    tilt_sigma_rad: 0.002     # of a range's: (tilt (r^2 + h^2) / h)^2. Both as the sim's walking camera errs
                              # (sim/scenario.hpp ErrorModel; test_sim_world holds them equal)
    height_mm: 460            # h, as detection.yaml's noise model takes it (the upper camera stands at 460-510 mm)
    max_scale: 30             # at most this many times (a burst of keyframes at 30 Hz: 18 times)
  branch_likelihood_ratio: 0.25
  max_branches_per_update: 2
  max_hypotheses: 8
  prune_log_weight: -10
  merge_distance_mm: 150
  merge_angle_rad: 0.1
  unassociated_log_penalty: 4.0
  lost_keyframes: 4           # lost: this many keyframes in a row whose field measurements mostly fail,
  lost_min_measurements: 6    # with at least this many of them in the row
  lost_association_ratio: 0.34
  map_clutter:                # lines and corners here are the goal's frame on the ground:
    post_radius_mm: 200       # not on the map, so neither used nor counted as unassociated
    behind_goal_line_mm: 150
    beyond_field_mm: 300
  relocalize_sigma_mm: 800
  relocalize_sigma_rad: 0.6

history:                      # late teammate messages are re-applied at their stamp
  duration_s: 1.5
  snapshot_period_s: 0.1

ball:
  friction_deceleration_mm_s2: 350
  accel_sigma_mm_s2: 146       # continuous white acceleration (the velocity's sigma grows this much in 1 s)
  initial_velocity_sigma_mm_s: 1000
  gate: 13.8
  reset_after_misses: 3
  max_speed_mm_s: 8000
  history_s: 1.5
  rest_sigma_mm_per_sqrt_s: 5    # the resting model's random walk
  min_rolling_speed_mm_s: 100    # it rolls when at least this fast
  rolling_chi2: 9.21             # and its velocity is significant (2 dof, 99 %)
  edge_restitution: 0.5          # the carpet's edge sends it back with this share of its speed (0: it stops there)
  own_kick:                      # the own kick: the ball leaves along the heading
    speed_mm_s: 1800
    speed_sigma_mm_s: 450
    direction_sigma_deg: 8
    ahead_min_mm: 50             # the ball within reach: ahead of the robot's centre
    ahead_max_mm: 350
    across_mm: 150               # and this close to the kicking foot's line
    foot_offset_mm: 50

initial_poses:                # own team's field frame
  sideline_x_mm: [-3500, -2500, -1500, -500]
  sideline_sigma_x_mm: 600
  sideline_sigma_y_mm: 200
  sideline_sigma_rad: 0.2
  kickoff:                    # [x_mm, y_mm, heading_deg] of players 1, 2, ...
    - [-4300, 0, 0]
    - [-3000, 1000, 0]
    - [-3000, -1000, 0]
    - [-1500, 600, 0]
    - [-1000, -600, 0]
  kickoff_sigma_mm: 150
  kickoff_sigma_rad: 0.1
  penalty_return_x_mm: -3200
  penalty_return_sigma_mm: 300
  penalty_return_sigma_rad: 0.2
  known_start_sigma_mm: 100   # slat-perception --start-pose (a scenario's known start)
  known_start_sigma_rad: 0.05

# slat-behavior's game behavior (behavior/include/slat/behavior/game_behavior.hpp).
# Own team's field frame: x towards the opponent goal, mm, degrees.

roles:
  walk_speed_mm_s: 200     # for each robot's time to the ball
  turn_speed_rad_s: 1.0
  striker_bonus_s: 2.0     # the current striker keeps the role unless another is this much faster

striker:
  behind_ball_mm: 170      # robot centre behind the ball along the kick (the ball 100 mm ahead of the toes)
  foot_offset_mm: 50       # the kicking foot beside the centre
  align_within_mm: 350     # nearer than this: the slow, exact approach
  align_speed_mm_s: 120
  kick_along_mm: 45        # kick when the ball is this close to the kick spot, along
  kick_across_mm: 35       # and across
  kick_deg: 11             # and facing the kick direction within this
  go_around_mm: 400        # in front of the ball: walk around it this wide
  kick_timeout_s: 3.0
  wait_inside_mm: 300      # a ball out of the field is waited for this far inside the lines

walk:
  max_speed_mm_s: 220
  max_omega_rad_s: 1.0
  arrive_mm: 60
  arrive_deg: 7
  avoid_radius_mm: 550     # robots nearer than this to the way are walked around
  avoid_gain: 1.5

team_view:
  teammate_silent_s: 10.0  # not heard for this long: not in the team (a still robot sends few keyframes)
  ball_forgotten_s: 4.0

# READY: where each player (1..7) goes. With the kick-off one field player
# may stand in the centre circle; without it, everyone stays outside it.
ready_positions:
  own_kickoff:
    - [-4200, 0, 0]        # 1: the goalkeeper
    - [-400, 0, 0]         # 2: takes the kick-off
    - [-2000, -1100, 0]
    - [-1500, 1300, 0]
    - [-2800, 0, 0]
    - [-2500, -2200, 0]
    - [-2500, 2200, 0]
  their_kickoff:
    - [-4200, 0, 0]
    - [-1100, 0, 0]        # outside the circle (radius 750 mm)
    - [-2000, -1100, 0]
    - [-1500, 1300, 0]
    - [-2800, 0, 0]
    - [-2500, -2200, 0]
    - [-2500, 2200, 0]

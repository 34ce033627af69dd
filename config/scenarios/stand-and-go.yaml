# Uneven information (issue 9): the three robots of the trajectory run walk
# short legs and stand still between them, 5 to 7 s each time, heads
# scanning: a quarter to a half of the frames are at rest. A fixed rate
# spends as large a part of its frames there, where the view hardly changes;
# the thesis's gate takes few. The walkers steer by dead reckoning, so every
# keyframe setting walks the same paths (open loop) and only the estimate
# differs.
name: stand-and-go
duration_s: 60
seed: 4
error_model:
  scale_forward: 0.06
  scale_lateral: 0.10
  scale_turn: -0.04
  drift_rad_per_m: 0.05
  noise_translation: 0.04
  noise_rotation: 0.05
  slip_on_turn: 0.08
robots:
  - team: 1
    player: 1
    control: stack
    pose: [-3500, -1500, 0]
    head: {mode: scan, amplitude_deg: 45, period_s: 6, pitch_deg: 15}
    loop: true
    script:
      - pause: 6
      - go_to: [-2000, -1500]
        speed: 200
      - turn_to: 90
      - pause: 6
      - go_to: [-2000, 0]
        speed: 200
      - turn_to: 180
      - pause: 6
      - go_to: [-3500, 0]
        speed: 200
      - turn_to: -90
      - pause: 6
      - go_to: [-3500, -1500]
        speed: 200
      - turn_to: 0
  - team: 1
    player: 2
    control: stack
    pose: [0, -2500, 90]
    head: {mode: scan, amplitude_deg: 45, period_s: 5, pitch_deg: 15}
    loop: true
    script:
      - pause: 5
      - go_to: [0, -1000]
        speed: 180
      - turn_to: 0
      - pause: 5
      - turn_to: 90
      - go_to: [0, 1000]
        speed: 180
      - turn_to: 180
      - pause: 5
      - turn_to: -90
      - go_to: [0, -2500]
        speed: 180
      - turn_to: 90
  - team: 1
    player: 3
    control: stack
    pose: [3000, 0, 180]
    head: {mode: scan, amplitude_deg: 50, period_s: 7, pitch_deg: 15}
    error_model: {scale_turn: 0.02, drift_rad_per_m: -0.03}
    loop: true
    script:
      - pause: 7
      - go_to: [1500, 1200]
        speed: 200
      - turn_to: 0
      - pause: 7
      - go_to: [3000, 1200]
        speed: 200
      - turn_to: -90
      - pause: 7
      - go_to: [3000, 0]
        speed: 200
      - turn_to: 180

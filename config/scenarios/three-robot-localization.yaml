# Trajectory accuracy (thesis 5.3, Table 5.2): three robots of one team walk
# their own loops, all run by the slat stack; their odometry drifts through
# the error model (the thesis measured 320 to 640 mm odometry-only ATE; each
# NAO drifts its own way, so player 3 has its own turn error).
name: three-robot-localization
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
      - go_to: [-1000, -1500]
        speed: 200
      - turn_to: 90
      - go_to: [-1000, 1500]
        speed: 200
      - turn_to: 180
      - go_to: [-3500, 1500]
        speed: 200
      - turn_to: -90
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
      - go_to: [0, 2500]
        speed: 180
      - turn_to: -90
      - pause: 1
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
      - go_to: [1500, 1200]
        speed: 200
      - turn_to: 0
      - go_to: [3800, 1200]
        speed: 200
      - turn_to: -90
      - go_to: [3800, -1200]
        speed: 200
      - turn_to: 180
      - go_to: [1500, -1200]
        speed: 200
      - go_to: [3000, 0, 180]
        speed: 200

# Recovery after a referee carries a robot (issue 7): player 1 walks the
# loop of the three-robot run; at 8 s it is picked up and set down 1 m to the
# side and turned by 25 degrees, without its odometry knowing. Its
# teammates keep walking their loops.
name: referee-moves-a-robot
duration_s: 30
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
    teleports:
      - at_s: 8
        pose: [-2000, -500, 25]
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

# Stationary objects (thesis 5.2.1): one robot tours a quarter of the field
# (the opponent half, left side) past corners, the penalty area, the centre
# circle and the halfway line, turning on the spot between legs so that the
# landmark composition in view changes again and again. No other robots.
name: line-tour
duration_s: 90
seed: 3
robots:
  - team: 1
    player: 1
    control: stack
    pose: [300, 300, 0]
    head: {mode: fixed, yaw_deg: 0, pitch_deg: 15}
    script:
      - go_to: [2800, 300]
        speed: 200
      - turn_to: 90
      - go_to: [2800, 2500]
        speed: 200
      - turn_to: 0
      - pause: 1.5
      - turn_to: 180
      - go_to: [600, 2500]
        speed: 200
      - turn_to: -90
      - go_to: [600, 900]
        speed: 200
      - turn_to: 45
      - go_to: [3400, 1600]
        speed: 200
      - turn_to: -135

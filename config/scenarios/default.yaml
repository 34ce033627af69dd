# The default game scene (make run): three of our robots run by the slat
# stack against two scripted opponents, with the ball kicked about.
name: default
duration_s: 60
seed: 7
ball:
  position: [0, 0]
  friction_mm_s2: 250
  kicks:
    - {at_s: 5, velocity: [900, 300]}
    - {at_s: 18, velocity: [-1000, -200]}
    - {at_s: 32, velocity: [700, -600]}
    - {at_s: 47, velocity: [-500, 800]}
robots:
  - team: 1
    player: 1          # keeper
    control: stack
    pose: [-4300, 0, 0]
    head: {mode: scan, amplitude_deg: 60, period_s: 6, pitch_deg: 15}
    loop: true
    script:
      - go_to: [-4300, 600, 0]
        speed: 120
      - go_to: [-4300, -600, 0]
        speed: 120
  - team: 1
    player: 2          # defender
    control: stack
    pose: [-2500, -1500, 30]
    head: {mode: scan, amplitude_deg: 50, period_s: 5, pitch_deg: 15}
    loop: true
    script:
      - go_to: [-2000, 1000]
        speed: 180
      - go_to: [-1500, -1200]
        speed: 180
  - team: 1
    player: 3          # striker
    control: stack
    pose: [-800, 0, 0]
    head: {mode: scan, amplitude_deg: 45, period_s: 4, pitch_deg: 18}
    loop: true
    script:
      - go_to: [1500, 500]
        speed: 230
      - go_to: [2500, -800]
        speed: 230
      - go_to: [-500, -300]
        speed: 230
  - team: 2
    player: 1
    control: scripted
    pose: [4300, 0, 180]
    loop: true
    script:
      - go_to: [4300, -600, 180]
        speed: 120
      - go_to: [4300, 600, 180]
        speed: 120
  - team: 2
    player: 2
    control: scripted
    pose: [1500, 1500, -150]
    loop: true
    script:
      - go_to: [500, -500]
        speed: 200
      - go_to: [2500, 1200]
        speed: 200

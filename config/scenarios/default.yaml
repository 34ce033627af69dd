# The default game scene (make run): three of our robots play a kick-off
# through the sim's GameController (INITIAL, READY, SET, PLAYING), against
# two scripted opponents that walk about; player 3 is penalised for a while
# and put back by the referee at the sideline.
name: default
duration_s: 60
seed: 7
error_model:
  scale_forward: 0.06
  scale_lateral: 0.10
  scale_turn: -0.04
  drift_rad_per_m: 0.05
  noise_translation: 0.04
  noise_rotation: 0.05
  slip_on_turn: 0.08
ball:
  position: [0, 0]
  friction_mm_s2: 300
game:
  kicking_team: 1
  states:
    - {at_s: 0, state: initial}
    - {at_s: 1, state: ready}
    - {at_s: 19, state: set}
    - {at_s: 21, state: playing}
  penalties:
    - {at_s: 38, duration_s: 10, team: 1, player: 3}
robots:
  - team: 1
    player: 1          # the goalkeeper
    control: game
    pose: [-3500, -3000, 90]
  - team: 1
    player: 2
    control: game
    pose: [-1000, -3000, 90]
  - team: 1
    player: 3
    control: game
    pose: [-2200, -3000, 90]
    teleports:         # the referee takes it off, and back at the penalty mark's x
      - at_s: 39.5
        pose: [-3200, -3450, 90]
      - at_s: 48
        pose: [-3200, -3000, 90]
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
      - go_to: [2500, -1200]
        speed: 150
      - go_to: [2500, 1200]
        speed: 150

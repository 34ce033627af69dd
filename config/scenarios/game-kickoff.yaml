# A game scene (issue 8): three robots of team 1 play, from the sideline,
# through the GameController's states. The sim's GameController sends
# INITIAL, READY (walk to the kick-off positions), SET (stand), PLAYING
# (the planner assigns keeper, striker and defender; the striker goes to the
# ball and kicks it towards the opponent goal), and penalises player 3 for
# a while. Two opponents stand in the other half as obstacles.
name: game-kickoff
duration_s: 40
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
game:
  kicking_team: 1
  states:
    - {at_s: 0, state: initial}
    - {at_s: 1, state: ready}
    - {at_s: 19, state: set}
    - {at_s: 21, state: playing}
  penalties:
    - {at_s: 27, duration_s: 6, team: 1, player: 3}
robots:
  - team: 1
    player: 1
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
    teleports:              # the referee takes it off the field, and back in at the penalty mark's x
      - at_s: 28.5
        pose: [-3200, -3450, 90]
      - at_s: 33
        pose: [-3200, -3000, 90]
  - team: 2
    player: 1
    pose: [2000, 900, 180]
  - team: 2
    player: 2
    pose: [2800, -1200, 180]

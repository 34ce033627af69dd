# Thesis Figure 5.1(a): a still robot watches another walk past.
# The watcher (1.1) runs the slat stack and stands; the walker (2.1) is
# scripted: it crosses the watcher's view left to right, turns, comes back
# closer, and finally walks away out of view.
name: fig51a-still-watcher
duration_s: 40
seed: 1
robots:
  - team: 1
    player: 1
    control: stack
    pose: [-2500, 0, 0]          # x mm, y mm, heading deg
    head: {mode: fixed, yaw_deg: 0, pitch_deg: 12}
    script:
      - pause: 1000              # stands for the whole run
  - team: 2
    player: 1
    control: scripted
    pose: [-500, 2200, -90]
    script:
      - pause: 2
      - go_to: [-500, -2200]
        speed: 200
      - turn_to: 90
      - go_to: [-1200, 1800]
        speed: 180
      - go_to: [2500, 1800]
        speed: 220

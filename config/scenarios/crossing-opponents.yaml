# Two opponents cross in front of a still watcher, again and again (issue 7:
# tracks keep their identities through crossings). The watcher (1.1, slat
# stack) stands on the halfway line's side of the own half, its head still,
# looking down the field. Opponent 2.1 walks to and fro across its view at
# 2.5 m, opponent 2.2 the other way 0.6 m behind it; each leg, they pass
# the same bearing near the middle of the image, where the nearer hides the
# farther for a moment. About ten crossings in 100 s.
name: crossing-opponents
duration_s: 100
seed: 11
robots:
  - team: 1
    player: 1
    control: stack
    pose: [-2500, 0, 0]
    head: {mode: fixed, yaw_deg: 0, pitch_deg: 12}
    script:
      - pause: 100
  - team: 2
    player: 1
    control: scripted
    pose: [0, -1000, 90]
    loop: true
    script:
      - go_to: [0, 1000, 90]
        speed: 250
      - go_to: [0, -1000, -90]
        speed: 250
  - team: 2
    player: 2
    control: scripted
    pose: [600, 1000, -90]
    loop: true
    script:
      - go_to: [600, -1000, -90]
        speed: 250
      - go_to: [600, 1000, 90]
        speed: 250

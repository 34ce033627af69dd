# Thesis Figure 5.1(b): a walking robot watches another that starts moving
# later. The watcher (1.1, slat stack) walks forward down the field; the other
# robot (2.1) stands in its view until t = 6 s (frame 180 at 30 fps) and then
# walks across.
name: fig51b-walking-watcher
duration_s: 35
seed: 2
robots:
  - team: 1
    player: 1
    control: stack
    pose: [-3500, -300, 0]
    head: {mode: fixed, yaw_deg: 0, pitch_deg: 12}
    script:
      - go_to: [1500, -300]
        speed: 150
  - team: 2
    player: 1
    control: scripted
    pose: [500, 600, -90]
    script:
      - pause: 6
      - go_to: [500, -1800]
        speed: 180
      - go_to: [2500, -1800]
        speed: 200

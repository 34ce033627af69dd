# Kick with the right foot: shift the weight onto the left leg, lift and
# draw back the right foot, swing it forward, put it down, back to standing.
# (Poses from the kinematics; not yet tried on a robot.)
stiffness: 0.9
contact_s: 0.95   # the middle of the swing: the foot meets the ball
keyframes:
  - duration_s: 0.5   # weight onto the left foot
    joints: {LHipRoll: -0.15, RHipRoll: -0.15, LAnkleRoll: 0.15, RAnkleRoll: 0.15}
  - duration_s: 0.4   # lift and draw back
    joints: {RHipPitch: -0.7, RKneePitch: 1.4, RAnklePitch: -0.6}
  - duration_s: 0.15  # swing
    stiffness: 1.0
    joints: {RHipPitch: -0.95, RKneePitch: 0.4, RAnklePitch: 0.1}
  - duration_s: 0.4   # foot back down beside the left one
    stiffness: 0.9
    joints: {RHipPitch: -0.432, RKneePitch: 0.851, RAnklePitch: -0.419}
  - duration_s: 0.5   # weight back in the middle
    stiffness: 0.8
    joints: {LHipRoll: 0.0, RHipRoll: 0.0, LAnkleRoll: 0.0, RAnkleRoll: 0.0}

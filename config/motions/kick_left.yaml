# Kick with the left foot: shift the weight onto the right leg, lift and
# draw back the left foot, swing it forward, put it down, back to standing.
# (Poses from the kinematics; not yet tried on a robot.)
stiffness: 0.9
contact_s: 0.95   # the middle of the swing: the foot meets the ball
keyframes:
  - duration_s: 0.5   # weight onto the right foot
    joints: {LHipRoll: 0.15, RHipRoll: 0.15, LAnkleRoll: -0.15, RAnkleRoll: -0.15}
  - duration_s: 0.4   # lift and draw back
    joints: {LHipPitch: -0.7, LKneePitch: 1.4, LAnklePitch: -0.6}
  - duration_s: 0.15  # swing
    stiffness: 1.0
    joints: {LHipPitch: -0.95, LKneePitch: 0.4, LAnklePitch: 0.1}
  - duration_s: 0.4   # foot back down beside the right one
    stiffness: 0.9
    joints: {LHipPitch: -0.432, LKneePitch: 0.851, LAnklePitch: -0.419}
  - duration_s: 0.5   # weight back in the middle
    stiffness: 0.8
    joints: {LHipRoll: 0.0, RHipRoll: 0.0, LAnkleRoll: 0.0, RAnkleRoll: 0.0}

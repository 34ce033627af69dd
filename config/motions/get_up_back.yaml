# Get up from lying on the back: sit up with the arms behind, turn onto the
# knees, then stand. (Not yet tried on a robot.)
stiffness: 0.9
keyframes:
  - duration_s: 0.6   # arms behind, hands on the ground
    joints: {LShoulderPitch: 2.0, RShoulderPitch: 2.0, LShoulderRoll: 0.3, RShoulderRoll: -0.3,
             LElbowRoll: -0.1, RElbowRoll: 0.1, HeadPitch: 0.4}
  - duration_s: 0.7   # sit up, legs bent
    joints: {LHipPitch: -1.5, RHipPitch: -1.5, LKneePitch: 1.6, RKneePitch: 1.6,
             LAnklePitch: -0.8, RAnklePitch: -0.8}
  - duration_s: 0.7   # over the feet
    joints: {LHipYawPitch: -0.6, LHipRoll: 0.3, RHipRoll: -0.3, LKneePitch: 2.1, RKneePitch: 2.1,
             LAnklePitch: -1.18, RAnklePitch: -1.18, LShoulderPitch: 1.2, RShoulderPitch: 1.2}
  - duration_s: 1.0   # stand
    stiffness: 0.8
    joints: {LHipYawPitch: 0.0, LHipRoll: 0.0, RHipRoll: 0.0, HeadPitch: 0.0,
             LShoulderPitch: 1.5, RShoulderPitch: 1.5, LShoulderRoll: 0.15, RShoulderRoll: -0.15,
             LElbowRoll: -0.4, RElbowRoll: 0.4,
             LHipPitch: -0.432, LKneePitch: 0.851, LAnklePitch: -0.419,
             RHipPitch: -0.432, RKneePitch: 0.851, RAnklePitch: -0.419}

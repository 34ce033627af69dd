# Get up from lying on the front: arms push the chest up, knees under the
# body, sit back on the heels, then stand. (Not yet tried on a robot.)
stiffness: 0.9
keyframes:
  - duration_s: 0.6   # arms forward beside the head
    joints: {LShoulderPitch: -1.5, RShoulderPitch: -1.5, LShoulderRoll: 0.3, RShoulderRoll: -0.3,
             LElbowRoll: -0.05, RElbowRoll: 0.05, HeadPitch: -0.5}
  - duration_s: 0.6   # push up, knees forward
    joints: {LShoulderPitch: 0.0, RShoulderPitch: 0.0, LHipPitch: -1.5, RHipPitch: -1.5,
             LKneePitch: 2.1, RKneePitch: 2.1, LAnklePitch: -1.18, RAnklePitch: -1.18}
  - duration_s: 0.8   # sit back on the heels
    joints: {LShoulderPitch: 1.0, RShoulderPitch: 1.0, LHipPitch: -0.87, RHipPitch: -0.87, HeadPitch: 0.0}
  - duration_s: 1.0   # stand
    stiffness: 0.8
    joints: {LShoulderPitch: 1.5, RShoulderPitch: 1.5, LShoulderRoll: 0.15, RShoulderRoll: -0.15,
             LElbowRoll: -0.4, RElbowRoll: 0.4,
             LHipPitch: -0.432, LKneePitch: 0.851, LAnklePitch: -0.419,
             RHipPitch: -0.432, RKneePitch: 0.851, RAnklePitch: -0.419}

# Sit down: crouch with the knees fully bent, arms forward; the pose the
# robot is left in when it goes limp (the LoLA bridge's safe pose).
stiffness: 0.6
keyframes:
  - duration_s: 1.2
    joints: {HeadYaw: 0.0, HeadPitch: 0.0,
             LShoulderPitch: 0.9, LShoulderRoll: 0.1, LElbowYaw: -1.4, LElbowRoll: -1.0,
             RShoulderPitch: 0.9, RShoulderRoll: -0.1, RElbowYaw: 1.4, RElbowRoll: 1.0,
             LHipYawPitch: 0.0, LHipRoll: 0.0, LHipPitch: -0.87, LKneePitch: 2.11, LAnklePitch: -1.18, LAnkleRoll: 0.0,
             RHipRoll: 0.0, RHipPitch: -0.87, RKneePitch: 2.11, RAnklePitch: -1.18, RAnkleRoll: 0.0}
  - duration_s: 0.5
    stiffness: 0.2
    joints: {}

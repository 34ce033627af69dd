# Stand: the walk's standing pose (torso 315 mm above the ground, knees bent),
# from wherever the robot is (after sitting, a kick, a get-up).
stiffness: 0.8
keyframes:
  - duration_s: 1.0
    joints: {HeadYaw: 0.0, HeadPitch: 0.0,
             LShoulderPitch: 1.5, LShoulderRoll: 0.15, LElbowYaw: -1.2, LElbowRoll: -0.4, LWristYaw: 0.0,
             RShoulderPitch: 1.5, RShoulderRoll: -0.15, RElbowYaw: 1.2, RElbowRoll: 0.4, RWristYaw: 0.0,
             LHipYawPitch: 0.0, LHipRoll: 0.0, LHipPitch: -0.432, LKneePitch: 0.851, LAnklePitch: -0.419, LAnkleRoll: 0.0,
             RHipRoll: 0.0, RHipPitch: -0.432, RKneePitch: 0.851, RAnklePitch: -0.419, RAnkleRoll: 0.0}

# The NAO v6 cameras and where they sit on the robot, in millimetres and
# degrees. Read by slat::core::load_camera_config
# (core/include/slat/core/nao_kinematics.hpp). Offsets are the optical
# centres in the head frame (after HeadYaw and HeadPitch), x forward, z up.

torso:
  height_mm: 335            # torso frame origin above the ground, standing

neck:
  offset_mm: [0, 0, 126.5]  # HeadYaw/HeadPitch axes in the torso frame

upper:
  width: 640                # 640x480 or 320x240
  height: 480
  hfov_deg: 56.3
  vfov_deg: 43.7
  offset_mm: [58.71, 0, 63.64]
  pitch_deg: 1.2            # positive looks down

lower:
  width: 320                # 320x240 by default, 640x480 allowed
  height: 240
  hfov_deg: 56.3
  vfov_deg: 43.7
  offset_mm: [50.71, 0, 17.74]
  pitch_deg: 39.7

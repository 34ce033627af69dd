# The robot of the shared real dataset (../shared/datasets/nao-v6-field-poses,
# a NAO v6 of physar/landmark_based_slam_dataset): its camera calibration,
# which the dataset does not give. Read by
# slat::perception::preprocessing::real_camera_config (tests and tools that
# use the real images); the sim's robots use cameras.yaml as it is.
#
# Corrections are added to cameras.yaml's pitch_deg (positive looks down).
# `slat-perception-debug --calibrate-pitch` estimates the upper one: per
# pose the correction that puts the detected centre circle at the distance
# the motion capture gives, and their median.
upper_pitch_correction_deg: 6.0
lower_pitch_correction_deg: 0.0   # not estimated: the lower images see no circle

# The SPL field (RoboCup Standard Platform League rules), in millimetres.
# As in the rules, every length is measured to the centre of the painted
# lines. Read by slat::core::FieldModel (core/include/slat/core/field.hpp).

field:
  length: 9000              # goal line to goal line
  width: 6000               # sideline to sideline
  line_width: 50
  border_strip_width: 700   # carpet beyond the outer lines

centre_circle:
  diameter: 1500

penalty_area:
  length: 1650              # along x, from the goal line
  width: 4000               # along y

goal_area:
  length: 600
  width: 2200

penalty_mark:
  distance: 1300            # goal line to the centre of the mark
  size: 100                 # the cross is 100 x 100

goal:
  inner_width: 1500         # between the inner faces of the posts
  post_diameter: 100
  height: 800

ball:
  diameter: 100

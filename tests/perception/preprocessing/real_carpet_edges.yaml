# The carpet's far edge in the upper camera's image of each pose of the real
# dataset (../shared/datasets/nao-v6-field-poses/poseN/imagetop.jpg),
# labelled by hand on 3x enlargements with a 10 px grid: pixel columns u and
# rows v of a polyline, linear between its points, good to about 3 px. The
# edge is where the carpet's green meets what lies beyond it (a wall's
# white base, grey floor, a dark curtain); behind a robot, ball or post
# standing on it, it is where the edge runs on either side. The lower
# camera's images see no edge. Our own annotation: the images stay in
# ../shared.
pose1: {u: [0, 160, 320, 480, 640], v: [203, 198, 194, 190, 189]}
pose2: {u: [0, 100, 200, 400, 640], v: [313, 311, 309, 309, 310]}
pose3: {u: [0, 240, 320, 640], v: [298, 290, 288, 285]}
pose4: {u: [0, 640], v: [179, 158]}
pose5: {u: [0, 320, 640], v: [215, 209, 210]}

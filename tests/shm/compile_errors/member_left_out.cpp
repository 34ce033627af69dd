// Must not compile: the representation's list leaves out a member (tests/shm/CMakeLists.txt).
#include "slat/shm/schema.hpp"

struct Odometry {
  double x_mm = 0;
  double y_mm = 0;
  double theta = 0;  // added later, not listed
  SLAT_REPRESENTATION(Odometry, 1, x_mm, y_mm)
};

slat::shm::TypeInfo describe_it() { return slat::shm::describe<Odometry>(); }

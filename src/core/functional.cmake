# Functional data of mopred::core (B-spline basis, endpoint trajectory). Explicit source list.
target_sources(mopred_core PRIVATE
  src/core/bspline.cpp
  src/core/endpoint_trajectory.cpp
)

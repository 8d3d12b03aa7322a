# Skeletal formats of mopred::io (BVH, ASF/AMC, CSV, JSON motion). Explicit source list.
target_sources(mopred_io PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/bvh.cpp
  ${CMAKE_CURRENT_LIST_DIR}/asf_amc.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv_motion.cpp
  ${CMAKE_CURRENT_LIST_DIR}/json_motion.cpp
)

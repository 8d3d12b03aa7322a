# Motion file formats of mopred::io (C3D, TRC, BVH, ...). Sources are listed here, explicitly.
target_sources(mopred_io PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/c3d.cpp
  ${CMAKE_CURRENT_LIST_DIR}/trc.cpp
)
target_sources(mopred_io PRIVATE ${CMAKE_CURRENT_LIST_DIR}/read_motion.cpp)  # dispatch by extension

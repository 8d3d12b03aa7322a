# libFuzzer targets for the skeletal readers (BVH, ASF/AMC); included from fuzz/CMakeLists.txt
# (clang, -DMOPRED_BUILD_FUZZ=ON). As for c3d/trc, the reader source is compiled into the target
# with the fuzzer instrumentation.
#   ./bvh_fuzz -max_total_time=60 <corpus dir> ../shared/data/cmu ../shared/data/bandai-namco/data
#   ./amc_fuzz -max_total_time=60 <corpus dir> ../shared/data/cmu/02
foreach(fmt bvh amc)
  if(fmt STREQUAL "amc")
    set(_src ${PROJECT_SOURCE_DIR}/src/io/asf_amc.cpp)
  else()
    set(_src ${PROJECT_SOURCE_DIR}/src/io/bvh.cpp)
  endif()
  add_executable(${fmt}_fuzz ${CMAKE_CURRENT_LIST_DIR}/${fmt}_fuzz.cpp ${_src})
  target_include_directories(${fmt}_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src/io)
  target_link_libraries(${fmt}_fuzz PRIVATE Eigen3::Eigen mopred_warnings)
  target_compile_options(${fmt}_fuzz PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
    -fno-sanitize-recover=undefined)
  target_link_options(${fmt}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

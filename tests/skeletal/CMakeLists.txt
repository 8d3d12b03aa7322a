# Tests of the skeletal formats (BVH, ASF/AMC) and CSV/JSON motion documents. Data tests read
# ${MOPRED_SHARED_DATA}/cmu and /bandai-namco and skip with a message when they are absent.
mopred_add_test(bvh_test SOURCES bvh_test.cpp LIBS mopred::io)
mopred_add_test(asf_amc_test SOURCES asf_amc_test.cpp LIBS mopred::io)
mopred_add_test(csv_motion_test SOURCES csv_motion_test.cpp LIBS mopred::io)
mopred_add_test(json_motion_test SOURCES json_motion_test.cpp LIBS mopred::io)

# The fuzz entry points (fuzz/bvh_fuzz.cpp, fuzz/amc_fuzz.cpp) built with the plain replay driver:
# every file of the CMU and Bandai Namco folders, plus truncated and byte-flipped variants, must
# be read or rejected with ParseError, never crash.
foreach(fmt bvh amc)
  add_executable(${fmt}_replay ${PROJECT_SOURCE_DIR}/fuzz/${fmt}_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(${fmt}_replay PRIVATE mopred::io mopred_warnings)
endforeach()
add_test(NAME bvh_replay_corpus COMMAND bvh_replay --variants 8
  ${MOPRED_SHARED_DATA}/cmu ${MOPRED_SHARED_DATA}/bandai-namco/data)
add_test(NAME amc_replay_corpus COMMAND amc_replay --variants 16 ${MOPRED_SHARED_DATA}/cmu/02)
set_tests_properties(bvh_replay_corpus amc_replay_corpus PROPERTIES SKIP_RETURN_CODE 77)

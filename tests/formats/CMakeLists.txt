# Tests of the motion file formats (C3D, TRC, ...). Data tests read ${MOPRED_SHARED_DATA}/formats
# and skip with a message when it is absent.
mopred_add_test(c3d_test SOURCES c3d_test.cpp LIBS mopred::io)
mopred_add_test(trc_test SOURCES trc_test.cpp LIBS mopred::io)

# The fuzz entry points built with a plain replay driver (any compiler): every file of the corpus,
# plus truncated and byte-flipped variants, must be read or rejected with ParseError, never crash.
foreach(fmt c3d trc)
  add_executable(${fmt}_replay ${PROJECT_SOURCE_DIR}/fuzz/${fmt}_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(${fmt}_replay PRIVATE mopred::io mopred_warnings)
endforeach()
add_test(NAME c3d_replay_corpus COMMAND c3d_replay --variants 8
  ${MOPRED_SHARED_DATA}/formats/bad ${MOPRED_SHARED_DATA}/formats/c3d)
add_test(NAME trc_replay_corpus COMMAND trc_replay --variants 8
  ${MOPRED_SHARED_DATA}/formats/bad ${MOPRED_SHARED_DATA}/formats/trc
  ${MOPRED_SHARED_DATA}/formats/c3d/opensim)
set_tests_properties(c3d_replay_corpus trc_replay_corpus PROPERTIES SKIP_RETURN_CODE 77)

# Tests of the JSON io layer (include/mopred/io/json_util.hpp, linkage_json.hpp, chain_json.hpp).
# Fixtures: tests/data/linkage/ and tests/data/chain/ (shared with the CLI tests in tests/apps/).
mopred_add_test(json_util_test SOURCES json_util_test.cpp LIBS mopred::io)
mopred_add_test(linkage_json_test SOURCES linkage_json_test.cpp LIBS mopred::io)
mopred_add_test(chain_json_test SOURCES chain_json_test.cpp LIBS mopred::io)

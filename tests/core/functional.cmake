# Tests of the functional data headers.
mopred_add_test(bspline_test SOURCES bspline_test.cpp LIBS mopred::core)
mopred_add_test(endpoint_trajectory_test SOURCES endpoint_trajectory_test.cpp LIBS mopred::core)

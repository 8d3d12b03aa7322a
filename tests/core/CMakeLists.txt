mopred_add_test(linkage_test SOURCES linkage_test.cpp LIBS mopred::core)
mopred_add_test(feasible_range_test SOURCES feasible_range_test.cpp LIBS mopred::core)
mopred_add_test(chain_plan_test SOURCES chain_plan_test.cpp LIBS mopred::core)
mopred_add_test(body_plan_test SOURCES body_plan_test.cpp LIBS mopred::core mopred::io)

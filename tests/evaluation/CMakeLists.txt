# Tests of the evaluation (include/mopred/evaluation/, include/mopred/io/evaluation_report.hpp,
# mopred evaluate): hand-made sets whose errors are computed by hand in the tests, and the
# hugmp-reach data test (skips without ../shared/data/hugmp-reach).
mopred_add_test(time_normalize_test SOURCES time_normalize_test.cpp LIBS mopred::core)
mopred_add_test(motion_error_test SOURCES motion_error_test.cpp LIBS mopred::core)
mopred_add_test(summary_test SOURCES summary_test.cpp LIBS mopred::core)
mopred_add_test(eval_set_test SOURCES eval_set_test.cpp LIBS mopred::core mopred::io)
mopred_add_test(cross_validation_test SOURCES cross_validation_test.cpp LIBS mopred::core)
mopred_add_test(natural_variation_test SOURCES natural_variation_test.cpp LIBS mopred::core mopred::io)
mopred_add_test(baselines_test SOURCES baselines_test.cpp LIBS mopred::core mopred::io)
mopred_add_test(evaluate_test SOURCES evaluate_test.cpp LIBS mopred::core mopred::io)
mopred_add_test(method_registry_test SOURCES method_registry_test.cpp LIBS mopred::core mopred::io)
mopred_add_test(evaluation_report_test SOURCES evaluation_report_test.cpp
  LIBS mopred::io mopred::core nlohmann_json::nlohmann_json)
# The CLI end to end on a tiny database built by the test.
if(TARGET mopred)
  mopred_add_test(evaluate_cli_test SOURCES evaluate_cli_test.cpp
    LIBS mopred::db mopred::io mopred::core nlohmann_json::nlohmann_json)
  target_compile_definitions(evaluate_cli_test PRIVATE MOPRED_BINARY="$<TARGET_FILE:mopred>")
  add_dependencies(evaluate_cli_test mopred)
endif()
# Real data (skips without ../shared/data/hugmp-reach).
mopred_add_test(hugmp_natural_variation_test SOURCES hugmp_natural_variation_test.cpp LIBS mopred::io mopred::core)
mopred_add_test(duplicates_test SOURCES duplicates_test.cpp LIBS mopred::core mopred::io)
mopred_add_test(predictor_methods_test SOURCES predictor_methods_test.cpp LIBS mopred::core mopred::io)
# Real data (skips without ../shared/data/hugmp-reach): knn and warp, neighbours spied on.
mopred_add_test(hugmp_predictor_methods_test SOURCES hugmp_predictor_methods_test.cpp LIBS mopred::io mopred::core)
# The regression method refitted per fold: exact relations, an independent least-squares fit, spies.
mopred_add_test(regression_method_test SOURCES regression_method_test.cpp LIBS mopred::core mopred::io)

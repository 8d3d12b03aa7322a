cmake_minimum_required(VERSION 3.25)
project(mopred VERSION 0.1.0 DESCRIPTION "Data-based human motion prediction" LANGUAGES CXX)

# Top-level detection (as fmt does): tests, benchmarks and apps default on only when mopred is the
# main project, not when it is pulled in with add_subdirectory().
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MOPRED_MASTER_PROJECT ON)
else()
  set(MOPRED_MASTER_PROJECT OFF)
endif()

option(MOPRED_WERROR "Treat compiler warnings as errors" OFF)
option(MOPRED_BUILD_APPS "Build the mopred command-line tool" ${MOPRED_MASTER_PROJECT})
option(MOPRED_BUILD_TESTS "Build the test suite (GoogleTest, rapidcheck)" ${MOPRED_MASTER_PROJECT})
option(MOPRED_BUILD_BENCH "Build the benchmarks (Google Benchmark, Orocos KDL peer)" ${MOPRED_MASTER_PROJECT})
option(MOPRED_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_library(mopred_warnings INTERFACE)
# -Wno-restrict: GCC 12 reports a false -Wrestrict in std::string concatenation (GCC PR 105329).
target_compile_options(mopred_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${MOPRED_WERROR}>:-Werror>)

# ---- mopred::core: Eigen only; no file, clock or network access --------------------------------
add_library(mopred_core
  src/core/linkage.cpp
  src/core/chain_plan.cpp
  src/core/body_plan.cpp
  src/core/motion.cpp
  src/core/marker_map.cpp
  src/core/clean.cpp
  src/core/phases.cpp
  src/core/frame_range.cpp
  src/core/placement.cpp
  src/core/descriptor.cpp
)
include(src/core/functional.cmake)  # B-spline basis, endpoint trajectories
include(src/core/evaluation.cmake)  # cross-validation, natural variation, baselines (issue 7)
include(src/core/regression.cmake)  # formula, design matrices, OLS, rlm, MANOVA (issue 6)
include(src/core/anthropometry.cmake)  # segment lengths from stature (issue 5)
include(src/core/predict.cmake)  # neighbours, descriptor averages, the predictor (issue 5)
add_library(mopred::core ALIAS mopred_core)
set_target_properties(mopred_core PROPERTIES OUTPUT_NAME mopred_core EXPORT_NAME core)
target_include_directories(mopred_core PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mopred_core PUBLIC Eigen3::Eigen PRIVATE $<BUILD_INTERFACE:mopred_warnings>)
target_compile_features(mopred_core PUBLIC cxx_std_20)
# The core never reads errno: without it, std::sqrt is one instruction (no domain-check branch)
# and loops over square roots vectorise. Results are bit-identical (sqrt is correctly rounded).
target_compile_options(mopred_core PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno>)

# ---- mopred::io: JSON and motion file formats around the core -----------------------------------
find_package(nlohmann_json 3.10 REQUIRED)
add_library(mopred_io
  src/io/json_util.cpp
  src/io/linkage_json.cpp
  src/io/chain_json.cpp
  src/io/marker_map_json.cpp
  src/io/descriptor_json.cpp
  src/io/prediction_json.cpp
  src/io/regression_model_json.cpp
  src/io/svg_plot.cpp
  src/io/lengths_json.cpp
)
include(src/io/formats.cmake)   # motion file readers/writers (C3D, TRC)
include(src/io/skeletal.cmake)  # skeletal formats (BVH, ASF/AMC) and CSV/JSON motion documents
include(src/io/evaluation.cmake)  # evaluation reports (JSON, Markdown)
include(src/io/anthropometry.cmake)  # ANSUR II CSVs and segment maps, stature model JSON
include(src/io/viewer.cmake)    # the browser viewer page (web/viewer embedded, three.js from npm)
add_library(mopred::io ALIAS mopred_io)
set_target_properties(mopred_io PROPERTIES OUTPUT_NAME mopred_io EXPORT_NAME io)
target_include_directories(mopred_io PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(mopred_io PUBLIC mopred_core PRIVATE nlohmann_json::nlohmann_json
  $<BUILD_INTERFACE:mopred_warnings>)

# The default linkage and data folders are compiled into the tools so a user needs no paths.
set(MOPRED_LINKAGE_DIR_BUILD "${PROJECT_SOURCE_DIR}/linkages")
set(MOPRED_LINKAGE_DIR_INSTALL "${CMAKE_INSTALL_FULL_DATADIR}/mopred/linkages")
set(MOPRED_ANTHROPOMETRY_DIR_BUILD "${PROJECT_SOURCE_DIR}/anthropometry")
set(MOPRED_ANTHROPOMETRY_DIR_INSTALL "${CMAKE_INSTALL_FULL_DATADIR}/mopred/anthropometry")
include(src/io/shipped_files.cmake)  # io::resolve_linkage, io::shipped_stature_model

add_subdirectory(src/db)  # mopred::db (SQLite)
add_subdirectory(src/service)  # mopred::service (one prediction front for every edge)
add_subdirectory(synth)   # mopred::synth (synthetic box-task database)

if(MOPRED_BUILD_APPS)
  add_subdirectory(apps/mopred)
  add_subdirectory(tools)  # mopred_loadtest (HTTP load test of mopred serve)
endif()

include(python/find_python.cmake)  # MOPRED_BUILD_PYTHON: default ON when pybind11 and numpy are found
if(MOPRED_BUILD_PYTHON)
  add_subdirectory(python)  # the Python module mopred (docs/python.md)
endif()

if(MOPRED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(MOPRED_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(MOPRED_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- install: headers, libraries, CMake package ----------------------------------------------
include(CMakePackageConfigHelpers)
install(DIRECTORY include/mopred DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS mopred_core mopred_io mopred_db mopred_service EXPORT mopredTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT mopredTargets NAMESPACE mopred:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mopred)
configure_package_config_file(cmake/mopredConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mopredConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mopred)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mopredConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mopredConfig.cmake ${PROJECT_BINARY_DIR}/mopredConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mopred)
install(DIRECTORY linkages/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mopred/linkages)
install(DIRECTORY anthropometry/ DESTINATION ${CMAKE_INSTALL_DATADIR}/mopred/anthropometry)

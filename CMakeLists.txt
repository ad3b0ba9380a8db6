cmake_minimum_required(VERSION 3.25)
project(graincal VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(GRAINCAL_WERROR "Treat warnings as errors" OFF)
# libFuzzer targets for the readers of users' files (tests/fuzz; scripts/fuzz.sh builds them in
# build-fuzz with clang): every target is compiled with AddressSanitizer and UBSan, and the
# libraries with fuzzer coverage instrumentation.
option(GRAINCAL_FUZZ "Build the libFuzzer targets (clang only)" OFF)
# Every target with AddressSanitizer and UBSan (scripts/sanitize.sh: the unit tests in
# build-asan); any report is fatal.
option(GRAINCAL_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(GRAINCAL_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRAINCAL_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GRAINCAL_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
set(GRAINCAL_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
if(GRAINCAL_WERROR)
  list(APPEND GRAINCAL_WARNINGS -Werror)
endif()

find_package(fmt REQUIRED)
find_package(NLopt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(tl-expected REQUIRED)
find_package(Threads REQUIRED)
# Optional: without it the native kernel runs one thread per simulation.
find_package(OpenMP COMPONENTS CXX)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
find_package(GTest REQUIRED)

# The graincal git commit, recorded in every result's provenance.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE GRAINCAL_GIT_COMMIT
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRAINCAL_GIT_COMMIT)
  set(GRAINCAL_GIT_COMMIT "unknown")
endif()
# Re-run this step when HEAD moves, so provenance never names a stale commit.
execute_process(COMMAND git rev-parse --git-path HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE GRAINCAL_GIT_HEAD_FILE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git symbolic-ref -q HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE GRAINCAL_GIT_BRANCH_REF
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
foreach(git_file IN ITEMS "${GRAINCAL_GIT_HEAD_FILE}" ".git/${GRAINCAL_GIT_BRANCH_REF}" ".git/packed-refs")
  if(git_file AND NOT IS_ABSOLUTE "${git_file}")
    set(git_file "${CMAKE_SOURCE_DIR}/${git_file}")
  endif()
  if(git_file AND EXISTS "${git_file}" AND NOT IS_DIRECTORY "${git_file}")
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${git_file}")
  endif()
endforeach()

# All logic lives in the library, one static library per layer (src/<layer>/), each linked
# only to the layers it builds on (cmake/GraincalLayers.cmake); including a header of a
# higher layer fails this configure step. New files in a layer's folder join it unedited.
include(${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake)
graincal_check_layers(${CMAKE_SOURCE_DIR})
configure_file(${CMAKE_SOURCE_DIR}/src/core/version.cpp.in ${CMAKE_BINARY_DIR}/generated/version.cpp @ONLY)
set(GRAINCAL_EXTERNAL_numerics fmt::fmt NLopt::nlopt Eigen3::Eigen)
set(GRAINCAL_EXTERNAL_core nlohmann_json::nlohmann_json tl::expected)
set(GRAINCAL_EXTERNAL_io tomlplusplus::tomlplusplus)
set(GRAINCAL_EXTERNAL_runner Threads::Threads)
set(GRAINCAL_EXTERNAL_native VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
set(GRAINCAL_EXTERNAL_evaluate Threads::Threads)
set(GRAINCAL_EXTERNAL_verify tomlplusplus::tomlplusplus)
add_library(graincal INTERFACE)
foreach(layer IN LISTS GRAINCAL_LAYERS)
  file(GLOB_RECURSE layer_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/${layer}/*.cpp)
  if(layer STREQUAL "core")
    list(APPEND layer_sources ${CMAKE_BINARY_DIR}/generated/version.cpp)
  endif()
  add_library(graincal_${layer} STATIC ${layer_sources})
  target_compile_options(graincal_${layer} PRIVATE ${GRAINCAL_WARNINGS})
  set(layer_links ${GRAINCAL_EXTERNAL_${layer}})
  foreach(dep IN LISTS GRAINCAL_LAYER_DEPS_${layer})
    list(APPEND layer_links graincal_${dep})
  endforeach()
  target_link_libraries(graincal_${layer} PUBLIC ${layer_links})
  target_link_libraries(graincal INTERFACE graincal_${layer})
endforeach()
target_include_directories(graincal_numerics PUBLIC ${CMAKE_SOURCE_DIR}/src)
if(OpenMP_CXX_FOUND)
  target_link_libraries(graincal_native PRIVATE OpenMP::OpenMP_CXX)
endif()
# The pair loop of the native kernel is vectorised: errno and FP traps would forbid it (no
# result changes: neither flag reorders arithmetic), and FMA contraction stays off so that
# every instruction set computes the same bits.
set_source_files_properties(${CMAKE_SOURCE_DIR}/src/native/pair_kernel.cpp PROPERTIES
  COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math;-ffp-contract=off")
target_compile_definitions(graincal_numerics PUBLIC GRAINCAL_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# The thin CLI: one file per subcommand.
file(GLOB GRAINCAL_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/calib/*.cpp)
add_executable(calib ${GRAINCAL_CLI_SOURCES})
target_compile_options(calib PRIVATE ${GRAINCAL_WARNINGS})
target_link_libraries(calib PRIVATE graincal CLI11::CLI11)

enable_testing()
include(GoogleTest)
file(GLOB GRAINCAL_UNIT_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/unit/*.cpp)
# Test doubles (the analytic fake oedometer) and shared test helpers.
file(GLOB GRAINCAL_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/support/*.cpp)
add_executable(graincal_tests ${GRAINCAL_UNIT_TESTS} ${GRAINCAL_TEST_SUPPORT})
target_compile_options(graincal_tests PRIVATE ${GRAINCAL_WARNINGS})
target_link_libraries(graincal_tests PRIVATE graincal GTest::gtest_main)
target_include_directories(graincal_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
target_compile_definitions(graincal_tests PRIVATE
  GRAINCAL_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data"
  GRAINCAL_CALIB_EXE="$<TARGET_FILE:calib>")
gtest_discover_tests(graincal_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
# The layer rule on the tree itself, and on a planted violation, whose exact message it must print.
add_test(NAME layers.tree COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -P ${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake)
add_test(NAME layers.planted_violation COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}/tests/data/layers
         -P ${CMAKE_SOURCE_DIR}/cmake/CheckLayers.cmake)
set_tests_properties(layers.tree layers.planted_violation PROPERTIES LABELS unit)
set_tests_properties(layers.planted_violation PROPERTIES PASS_REGULAR_EXPRESSION
  "src/core/uses_study.hpp: layer 'core' includes \"study/calibration.hpp\" of layer 'study' above it \\(it may include: core, numerics\\)")

# Long LIGGGHTS runs: their own label, not in the default suite (ctest -L long).
file(GLOB GRAINCAL_LONG_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/long/*.cpp)
if(GRAINCAL_LONG_TESTS)
  add_executable(graincal_long_tests ${GRAINCAL_LONG_TESTS} ${GRAINCAL_TEST_SUPPORT})
  target_compile_options(graincal_long_tests PRIVATE ${GRAINCAL_WARNINGS})
  target_link_libraries(graincal_long_tests PRIVATE graincal GTest::gtest_main)
  target_include_directories(graincal_long_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_compile_definitions(graincal_long_tests PRIVATE
    GRAINCAL_TEST_DATA="${CMAKE_SOURCE_DIR}/tests/data")
  gtest_discover_tests(graincal_long_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS long)
endif()

# Benchmarks print side-by-side ratios; they are targets, never timed tests.
file(GLOB GRAINCAL_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/bench/*.cpp)
foreach(bench_source ${GRAINCAL_BENCH_SOURCES})
  get_filename_component(bench_name ${bench_source} NAME_WE)
  add_executable(${bench_name} EXCLUDE_FROM_ALL ${bench_source})
  target_link_libraries(${bench_name} PRIVATE graincal)
endforeach()

if(GRAINCAL_FUZZ)
  # One target per reader of users' files; each links only the layer it fuzzes.
  set(GRAINCAL_FUZZ_LIBS_instron graincal_io)
  set(GRAINCAL_FUZZ_LIBS_config graincal_io)
  set(GRAINCAL_FUZZ_LIBS_output_parser graincal_liggghts)
  foreach(target instron config output_parser)
    add_executable(fuzz_${target} ${CMAKE_SOURCE_DIR}/tests/fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE ${GRAINCAL_FUZZ_LIBS_${target}})
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()

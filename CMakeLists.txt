cmake_minimum_required(VERSION 3.16)
project(tetratree VERSION 0.1.0 LANGUAGES CXX)

option(TETRATREE_BUILD_TESTS "Build the GoogleTest suite" ON)
option(TETRATREE_BUILD_BENCHMARKS "Build the Google Benchmark kernels" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

# Signs are computed everywhere in this library: no fused multiply-add
# contraction (it changes the rounding of a*b+c), no fast-math, and the rounding
# mode must be respected for CGAL's interval arithmetic.
set(TETRATREE_FP_FLAGS -ffp-contract=off -frounding-math -fno-fast-math)
set(TETRATREE_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

file(GLOB TETRATREE_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/*.cpp)
add_library(tetratree_lib STATIC ${TETRATREE_LIB_SOURCES})
target_include_directories(tetratree_lib PUBLIC ${CMAKE_SOURCE_DIR}/include)
target_compile_options(tetratree_lib PRIVATE ${TETRATREE_WARNINGS} PUBLIC ${TETRATREE_FP_FLAGS})
target_link_libraries(tetratree_lib PUBLIC CGAL::CGAL Threads::Threads nlohmann_json::nlohmann_json)
set_target_properties(tetratree_lib PROPERTIES OUTPUT_NAME tetratree)

file(GLOB TETRATREE_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/cli/*.cpp)
add_executable(tetratree ${TETRATREE_CLI_SOURCES})
target_compile_options(tetratree PRIVATE ${TETRATREE_WARNINGS})
target_link_libraries(tetratree PRIVATE tetratree_lib CLI11::CLI11)
target_compile_definitions(tetratree PRIVATE TETRATREE_DATA_DIR="${CMAKE_SOURCE_DIR}/data/meshes")

if(TETRATREE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB TETRATREE_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*_test.cpp)
  add_executable(tetratree_tests ${TETRATREE_TEST_SOURCES} ${CMAKE_SOURCE_DIR}/tests/test_support.cpp)
  target_compile_options(tetratree_tests PRIVATE ${TETRATREE_WARNINGS})
  target_compile_definitions(tetratree_tests PRIVATE
    TETRATREE_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    TETRATREE_CLI="$<TARGET_FILE:tetratree>")
  target_link_libraries(tetratree_tests PRIVATE tetratree_lib GTest::gtest GTest::gtest_main)
  add_dependencies(tetratree_tests tetratree)
  # Tests whose name contains "Slow" (depth-4 reference figures, the oracle on
  # every mesh) carry the label "slow": `ctest -LE slow` skips them.
  gtest_discover_tests(tetratree_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow*"
    PROPERTIES LABELS "unit" TIMEOUT 900)
  gtest_discover_tests(tetratree_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow*"
    PROPERTIES LABELS "slow" TIMEOUT 1800)
endif()

if(TETRATREE_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB TETRATREE_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/benchmarks/*_bench.cpp)
    if(TETRATREE_BENCH_SOURCES)
      add_executable(tetratree_bench ${TETRATREE_BENCH_SOURCES})
      target_link_libraries(tetratree_bench PRIVATE tetratree_lib benchmark::benchmark benchmark::benchmark_main)
    endif()
  endif()
  # Baselines and tools of scripts/benchmark.sh (no Google Benchmark needed):
  # tetratree_baseline_epeck, tetratree_baseline_pmp, tetratree_subdivide.
  foreach(tool baseline_epeck baseline_pmp subdivide)
    if(EXISTS ${CMAKE_SOURCE_DIR}/benchmarks/${tool}.cpp)
      add_executable(tetratree_${tool} ${CMAKE_SOURCE_DIR}/benchmarks/${tool}.cpp)
      target_compile_options(tetratree_${tool} PRIVATE ${TETRATREE_WARNINGS})
      target_link_libraries(tetratree_${tool} PRIVATE tetratree_lib)
    endif()
  endforeach()
endif()

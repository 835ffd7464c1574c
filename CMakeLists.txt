cmake_minimum_required(VERSION 3.16)
project(tetratree VERSION 0.2.0 LANGUAGES CXX)

# Top-level build or add_subdirectory(): every path below is relative to this
# file (CMAKE_CURRENT_SOURCE_DIR), never to the including project.
set(TETRATREE_TOP_LEVEL OFF)
if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(TETRATREE_TOP_LEVEL ON)
endif()
option(TETRATREE_BUILD_CLI "Build the tetratree command-line tool" ON)
option(TETRATREE_BUILD_TESTS "Build the GoogleTest suite" ${TETRATREE_TOP_LEVEL})
option(TETRATREE_BUILD_BENCHMARKS "Build the Google Benchmark kernels and baselines" ${TETRATREE_TOP_LEVEL})
option(TETRATREE_INSTALL "Install the library and its CMake package" ${TETRATREE_TOP_LEVEL})
# scripts/sanitize.sh and scripts/fuzz.sh: one clang build (build-clang/) for both.
option(TETRATREE_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TETRATREE_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang; implies TETRATREE_SANITIZE)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(TETRATREE_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

if(TETRATREE_FUZZ)
  set(TETRATREE_SANITIZE ON)
  # Coverage instrumentation for libFuzzer in every target; the harnesses link the fuzzer itself.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(TETRATREE_SANITIZE)
  # Any report is fatal (no recovery), so that a test or a fuzz run fails on it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
endif()

find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)

set(TT_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# Signs are computed everywhere in this library: no fused multiply-add
# contraction (it changes the rounding of a*b+c), no fast-math, and the rounding
# mode must be respected for CGAL's interval arithmetic.
set(TETRATREE_FP_FLAGS -ffp-contract=off -frounding-math -fno-fast-math)
set(TETRATREE_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter)

# --- the core library: tetratree::tetratree ----------------------------------
# Components, bottom up: system (process set-up), numbers, mesh, tree, cases, remesh, model, io, verify,
# deform, update, query.
set(TETRATREE_CORE_COMPONENTS system numbers mesh tree cases remesh model io verify deform update query)
set(TETRATREE_CORE_SOURCES)
foreach(c ${TETRATREE_CORE_COMPONENTS})
  file(GLOB s CONFIGURE_DEPENDS ${TT_DIR}/src/${c}/*.cpp)
  list(APPEND TETRATREE_CORE_SOURCES ${s})
endforeach()
add_library(tetratree_core STATIC ${TETRATREE_CORE_SOURCES})
add_library(tetratree::tetratree ALIAS tetratree_core)
target_include_directories(tetratree_core PUBLIC
  $<BUILD_INTERFACE:${TT_DIR}/include> $<INSTALL_INTERFACE:include>)
target_compile_options(tetratree_core PRIVATE ${TETRATREE_WARNINGS} PUBLIC ${TETRATREE_FP_FLAGS})
target_link_libraries(tetratree_core PUBLIC CGAL::CGAL Threads::Threads)
set_target_properties(tetratree_core PROPERTIES OUTPUT_NAME tetratree EXPORT_NAME tetratree
                                               POSITION_INDEPENDENT_CODE ON)

# --- the robustness study and limit-case generators: tetratree::study --------
file(GLOB TETRATREE_STUDY_SOURCES CONFIGURE_DEPENDS ${TT_DIR}/src/study/*.cpp)
add_library(tetratree_study STATIC ${TETRATREE_STUDY_SOURCES})
add_library(tetratree::study ALIAS tetratree_study)
target_compile_options(tetratree_study PRIVATE ${TETRATREE_WARNINGS})
target_link_libraries(tetratree_study PUBLIC tetratree_core)
set_target_properties(tetratree_study PROPERTIES OUTPUT_NAME tetratree_study EXPORT_NAME study
                                                POSITION_INDEPENDENT_CODE ON)

# --- pictures: tetratree::render (rasterizer, colourings, PNG through libpng) -
# Its own small library so that the core does not depend on libpng; no CGAL
# in its headers.
find_package(PNG REQUIRED)
file(GLOB TETRATREE_RENDER_SOURCES CONFIGURE_DEPENDS ${TT_DIR}/src/render/*.cpp)
add_library(tetratree_render STATIC ${TETRATREE_RENDER_SOURCES})
add_library(tetratree::render ALIAS tetratree_render)
target_compile_options(tetratree_render PRIVATE ${TETRATREE_WARNINGS})
target_link_libraries(tetratree_render PUBLIC tetratree_core PRIVATE PNG::PNG)
set_target_properties(tetratree_render PROPERTIES OUTPUT_NAME tetratree_render EXPORT_NAME render
                                                 POSITION_INDEPENDENT_CODE ON)

# --- the command-line tool (JSON and CLI11 live here only) -------------------
if(TETRATREE_BUILD_CLI OR TETRATREE_BUILD_TESTS)
  find_package(nlohmann_json REQUIRED)
  find_package(CLI11 CONFIG REQUIRED)
  file(GLOB TETRATREE_CLI_SOURCES CONFIGURE_DEPENDS ${TT_DIR}/src/cli/*.cpp)
  add_executable(tetratree ${TETRATREE_CLI_SOURCES})
  target_compile_options(tetratree PRIVATE ${TETRATREE_WARNINGS})
  target_link_libraries(tetratree PRIVATE tetratree_core tetratree_study tetratree_render nlohmann_json::nlohmann_json CLI11::CLI11)
  target_compile_definitions(tetratree PRIVATE TETRATREE_DATA_DIR="${TT_DIR}/data/meshes")
endif()

if(TETRATREE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  file(GLOB_RECURSE TETRATREE_TEST_SOURCES CONFIGURE_DEPENDS ${TT_DIR}/tests/*_test.cpp)
  add_executable(tetratree_tests ${TETRATREE_TEST_SOURCES} ${TT_DIR}/tests/test_support.cpp)
  target_include_directories(tetratree_tests PRIVATE ${TT_DIR}/tests)
  target_compile_options(tetratree_tests PRIVATE ${TETRATREE_WARNINGS})
  target_compile_definitions(tetratree_tests PRIVATE
    TETRATREE_SOURCE_DIR="${TT_DIR}"
    TETRATREE_CLI="$<TARGET_FILE:tetratree>")
  target_link_libraries(tetratree_tests PRIVATE tetratree_core tetratree_study tetratree_render
                                                nlohmann_json::nlohmann_json GTest::gtest GTest::gtest_main)
  add_dependencies(tetratree_tests tetratree)
  # The slow suite, by what the tests do; everything else is the unit suite
  # (`ctest -L unit`):
  #   Depth4/ReferenceFigures.*       the depth-4 reference model of every mesh
  #                                   (up to 85k triangles), each verified
  #   Meshes/OracleOnEveryMesh.*      the exact oracle beside the filtered path
  #                                   on every mesh at depths 1-4
  #   SharedMeshes/VerifyApproximateSlow.*   every mesh's depth-3 PLY verified
  #   UpdateSlow.*, LimitCases/UpdateSlowFamily.*   100+ random edits on every
  #                                   shared mesh and limit-case family, each step
  #                                   against a rebuild and verified
  #   DeformSlow.*                    deformations of every mesh at depth 4, verified
  #   QuerySolid.AgreesWithBruteForceOnSharedMeshesSlow   point in solid against
  #                                   an Epeck brute force on four shared meshes
  set(TETRATREE_SLOW_TESTS "Depth4/ReferenceFigures.*:Meshes/OracleOnEveryMesh.*:SharedMeshes/VerifyApproximateSlow.*:UpdateSlow.*:LimitCases/UpdateSlowFamily.*:DeformSlow.*:QuerySolid.AgreesWithBruteForceOnSharedMeshesSlow:ModelIoSlow.*")
  gtest_discover_tests(tetratree_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-${TETRATREE_SLOW_TESTS}"
    PROPERTIES LABELS "unit" TIMEOUT 900)
  gtest_discover_tests(tetratree_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "${TETRATREE_SLOW_TESTS}"
    PROPERTIES LABELS "slow" TIMEOUT 1800)
endif()

if(TETRATREE_FUZZ)
  file(GLOB TETRATREE_FUZZ_SOURCES CONFIGURE_DEPENDS ${TT_DIR}/fuzz/*_fuzz.cpp)
  foreach(src ${TETRATREE_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${TETRATREE_WARNINGS})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(${name} PRIVATE tetratree_core)
  endforeach()
endif()

if(TETRATREE_BUILD_BENCHMARKS)
  find_package(nlohmann_json REQUIRED)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    file(GLOB TETRATREE_BENCH_SOURCES CONFIGURE_DEPENDS ${TT_DIR}/benchmarks/*_bench.cpp)
    # update_bench.cpp is a program of its own (tetratree_update_bench, below).
    list(FILTER TETRATREE_BENCH_SOURCES EXCLUDE REGEX "update_bench\\.cpp$")
    if(TETRATREE_BENCH_SOURCES)
      add_executable(tetratree_bench ${TETRATREE_BENCH_SOURCES})
      target_link_libraries(tetratree_bench PRIVATE tetratree_core benchmark::benchmark benchmark::benchmark_main)
      target_compile_definitions(tetratree_bench PRIVATE TETRATREE_SOURCE_DIR="${TT_DIR}")
    endif()
  endif()
  # Baselines and tools of scripts/benchmark.sh (no Google Benchmark needed):
  # The query benchmark (point in solid and rays against CGAL and Embree):
  # tetratree_query_bench; Embree (Debian libembree-dev) only if found, and
  # only here, never in the library.
  if(EXISTS ${TT_DIR}/benchmarks/queries.cpp)
    add_executable(tetratree_query_bench ${TT_DIR}/benchmarks/queries.cpp)
    target_compile_options(tetratree_query_bench PRIVATE ${TETRATREE_WARNINGS})
    target_link_libraries(tetratree_query_bench PRIVATE tetratree_core)
    find_package(embree 3 QUIET)
    if(embree_FOUND)
      target_link_libraries(tetratree_query_bench PRIVATE embree)
      target_compile_definitions(tetratree_query_bench PRIVATE TETRATREE_WITH_EMBREE)
    endif()
  endif()
  # tetratree_baseline_epeck, tetratree_baseline_pmp, tetratree_subdivide,
  # tetratree_deform_compare, tetratree_floor (the bare double kernel).
  foreach(tool baseline_epeck baseline_pmp subdivide deform_compare floor)
    if(EXISTS ${TT_DIR}/benchmarks/${tool}.cpp)
      add_executable(tetratree_${tool} ${TT_DIR}/benchmarks/${tool}.cpp)
      target_compile_options(tetratree_${tool} PRIVATE ${TETRATREE_WARNINGS})
      target_link_libraries(tetratree_${tool} PRIVATE tetratree_core nlohmann_json::nlohmann_json)
    endif()
  endforeach()
  # Update vs rebuild in process (scripts/benchmark.sh section "update").
  add_executable(tetratree_update_bench ${TT_DIR}/benchmarks/update_bench.cpp)
  target_compile_options(tetratree_update_bench PRIVATE ${TETRATREE_WARNINGS})
  target_link_libraries(tetratree_update_bench PRIVATE tetratree_core)
endif()

# --- install and the CMake package: find_package(tetratree) ------------------
if(TETRATREE_INSTALL)
  include(GNUInstallDirs)
  include(CMakePackageConfigHelpers)
  install(TARGETS tetratree_core tetratree_study tetratree_render EXPORT tetratreeTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(DIRECTORY ${TT_DIR}/include/tetratree DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  if(TARGET tetratree AND TETRATREE_BUILD_CLI)
    install(TARGETS tetratree RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
  set(TETRATREE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/tetratree)
  install(EXPORT tetratreeTargets NAMESPACE tetratree:: DESTINATION ${TETRATREE_CMAKE_DIR})
  configure_package_config_file(${TT_DIR}/cmake/tetratreeConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/tetratreeConfig.cmake INSTALL_DESTINATION ${TETRATREE_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tetratreeConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tetratreeConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/tetratreeConfigVersion.cmake DESTINATION ${TETRATREE_CMAKE_DIR})
endif()

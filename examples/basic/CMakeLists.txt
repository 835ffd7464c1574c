# A program that uses tetratree as a library: read a mesh, build its depth-3
# exact model, verify it, print the counts.
#
# Against an installed tetratree (cmake --install):
#   cmake -S examples/basic -B build-example -DCMAKE_PREFIX_PATH=/where/it/is
# Or from the source tree, built along (add_subdirectory):
#   cmake -S examples/basic -B build-example -DTETRATREE_SOURCE_DIR=/path/to/tetratree
cmake_minimum_required(VERSION 3.16)
project(tetratree_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

if(TETRATREE_SOURCE_DIR)
  add_subdirectory(${TETRATREE_SOURCE_DIR} tetratree EXCLUDE_FROM_ALL)
else()
  find_package(tetratree 0.2 REQUIRED)
endif()

add_executable(model_counts model_counts.cpp)
target_link_libraries(model_counts PRIVATE tetratree::tetratree)

cmake_minimum_required(VERSION 3.10)
project(placement_opt)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS wheelchair_hw wheelchair_sim slam_plugins)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES placement_core
  CATKIN_DEPENDS wheelchair_hw wheelchair_sim slam_plugins
)

# ROS-free core: state space, objective, optimisers, store, report.
include_directories(include ${wheelchair_hw_INCLUDE_DIRS} ${wheelchair_sim_INCLUDE_DIRS} ${slam_plugins_INCLUDE_DIRS})
file(GLOB PLACEMENT_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(placement_core ${PLACEMENT_CORE_SOURCES})
find_package(PkgConfig REQUIRED)
pkg_check_modules(SQLITE3 REQUIRED sqlite3)
find_package(Threads REQUIRED)
find_package(Eigen3 REQUIRED)
include_directories(${EIGEN3_INCLUDE_DIR})
target_link_libraries(placement_core ${wheelchair_hw_LIBRARIES} ${wheelchair_sim_LIBRARIES} ${slam_plugins_LIBRARIES}
  ${SQLITE3_LIBRARIES} Threads::Threads)

# The optimisers compared at equal budgets on the analytic objective (ROS-free).
add_executable(optimiser_bench tools/optimiser_bench_main.cpp)
target_include_directories(optimiser_bench PRIVATE test)
target_link_libraries(optimiser_bench placement_core)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_placement_core test/test_state_space.cpp test/test_optimisers.cpp)
  target_link_libraries(test_placement_core placement_core gtest_main)
  target_sources(test_placement_core PRIVATE test/test_search_optimisers.cpp)
endif()

# --- tools ---
add_executable(evaluate tools/evaluate_main.cpp)
target_link_libraries(evaluate placement_core)

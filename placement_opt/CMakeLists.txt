cmake_minimum_required(VERSION 3.10)
project(placement_opt)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS wheelchair_hw wheelchair_sim slam_plugins
  roscpp nodelet pluginlib std_msgs visualization_msgs)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES placement_core
  CATKIN_DEPENDS wheelchair_hw wheelchair_sim slam_plugins roscpp nodelet pluginlib std_msgs visualization_msgs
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
target_compile_definitions(placement_core PRIVATE PLACEMENT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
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
  catkin_add_gtest(test_optimisation_run test/test_optimisation_run.cpp)
  target_link_libraries(test_optimisation_run placement_core gtest_main)
  target_compile_definitions(test_optimisation_run PRIVATE PLACEMENT_CONFIG_DIR="${CMAKE_CURRENT_SOURCE_DIR}/config")
  catkin_add_nosetests(test/test_placement_report.py)
endif()

# --- tools ---
add_executable(evaluate tools/evaluate_main.cpp)
target_link_libraries(evaluate placement_core)
add_executable(objective_server tools/objective_server_main.cpp)
target_link_libraries(objective_server placement_core)
add_executable(optimise tools/optimise_main.cpp)
target_link_libraries(optimise placement_core)
target_compile_definitions(optimise PRIVATE PLACEMENT_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/scripts/placement_report")
catkin_install_python(PROGRAMS scripts/placement_report scripts/optimiser_benchmark scripts/placement_speed DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# --- ROS: the Optimiser nodelet ---
# placement_opt_ros: what the nodelet publishes and its parameters (src/ros/,
# kept out of placement_core, which stays ROS-free); placement_opt_nodelets:
# the Optimiser nodelet (nodelet_plugins.xml, exported in package.xml).
add_library(placement_opt_ros src/ros/optimiser_messages.cpp src/ros/optimiser_parameters.cpp)
target_include_directories(placement_opt_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src/ros ${catkin_INCLUDE_DIRS})
target_link_libraries(placement_opt_ros placement_core ${catkin_LIBRARIES})
add_library(placement_opt_nodelets src/ros/optimiser_nodelet.cpp)
target_link_libraries(placement_opt_nodelets placement_opt_ros placement_core ${catkin_LIBRARIES})
install(TARGETS placement_opt_ros placement_opt_nodelets
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # The message helpers without a ROS master.
  catkin_add_gtest(test_optimiser_messages test/test_optimiser_messages.cpp)
  target_link_libraries(test_optimiser_messages placement_opt_ros gtest_main)

  # The nodelet in a manager on a 6-evaluation optimisation, and with bad
  # parameters, checked by a gtest node.
  find_package(rostest REQUIRED)
  add_rostest_gtest(test_optimiser_nodelet test/optimiser_nodelet.test test/test_optimiser_nodelet.cpp)
  target_link_libraries(test_optimiser_nodelet placement_opt_ros ${catkin_LIBRARIES})
  add_dependencies(test_optimiser_nodelet placement_opt_nodelets)
endif()

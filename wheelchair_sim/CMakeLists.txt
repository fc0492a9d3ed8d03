cmake_minimum_required(VERSION 3.10)
project(wheelchair_sim)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

set(ROS_COMPONENTS roscpp nodelet pluginlib rosbag roslib sensor_msgs nav_msgs geometry_msgs
  rosgraph_msgs tf2_ros tf2_msgs)
find_package(catkin REQUIRED COMPONENTS wheelchair_hw ${ROS_COMPONENTS})
find_package(octomap REQUIRED)
find_package(ZLIB REQUIRED)

# Worlds generated at build time (small room, radish logs) land here.
set(WORLDS_OUTPUT_DIR ${CATKIN_DEVEL_PREFIX}/share/${PROJECT_NAME}/worlds)
file(MAKE_DIRECTORY ${WORLDS_OUTPUT_DIR})
# The shared datasets beside the repository (see ../shared/datasets/README.md).
get_filename_component(DATASETS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../../shared/datasets ABSOLUTE)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES wheelchair_sim_core
  CATKIN_DEPENDS wheelchair_hw ${ROS_COMPONENTS}
)

# The core sees only wheelchair_hw, OctoMap, libpng and zlib: no ROS headers.
include_directories(include ${wheelchair_hw_INCLUDE_DIRS} ${OCTOMAP_INCLUDE_DIRS})

# ROS-free core: every src/*.cpp except the ROS skin (src/ros/) and tool mains.
file(GLOB CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(wheelchair_sim_core ${CORE_SOURCES})
target_link_libraries(wheelchair_sim_core ${wheelchair_hw_LIBRARIES} ${OCTOMAP_LIBRARIES} ZLIB::ZLIB)
target_compile_definitions(wheelchair_sim_core PRIVATE WHEELCHAIR_WORLDS_DIR="${WORLDS_OUTPUT_DIR}")

install(TARGETS wheelchair_sim_core
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_sim_core
    test/test_map_file.cpp
    test/test_obstacle_grid.cpp
    test/test_ray_caster.cpp
    test/test_odometry_noise.cpp
    test/test_simulation.cpp
    test/test_circuit_files.cpp
    test/test_live_simulation.cpp)
  # wheelchair_can: the HAL's odometry, integrating the simulated encoder ticks.
  target_link_libraries(test_sim_core wheelchair_sim_core wheelchair_can gtest_main)
  target_compile_definitions(test_sim_core PRIVATE WORLDS_DIR="${WORLDS_OUTPUT_DIR}")
endif()

# --- worlds from the radish corrected logs (block owned by the world builder) ---
# build_world ray-traces the corrected scans of a CARMEN log into a map_server map.
add_executable(build_world tools/build_world_main.cpp)
target_link_libraries(build_world wheelchair_sim_core)
install(TARGETS build_world RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# intel, aces, freiburg079 and csail from ${DATASETS_DIR}/radish_corrected_logs
# (regenerated when the log or build_world changes); skipped with a warning
# when the dataset is not there.
set(RADISH_LOGS_DIR ${DATASETS_DIR}/radish_corrected_logs)
set(RADISH_WORLDS intel:intel-corrected aces:aces-corrected
  freiburg079:freiburg-079-corrected csail:csail-corrected)
set(RADISH_WORLD_FILES)
set(RADISH_INTEL_LOG "")
if(NOT IS_DIRECTORY ${RADISH_LOGS_DIR})
  message(WARNING "radish worlds not generated: ${RADISH_LOGS_DIR} does not exist")
  set(RADISH_WORLDS)
endif()
foreach(entry ${RADISH_WORLDS})
  string(REPLACE ":" ";" entry ${entry})
  list(GET entry 0 world)
  list(GET entry 1 log)
  set(log ${RADISH_LOGS_DIR}/${log}.log.gz)
  if(NOT EXISTS ${log})
    message(WARNING "radish world '${world}' not generated: ${log} does not exist")
    continue()
  endif()
  if(world STREQUAL "intel")
    set(RADISH_INTEL_LOG ${log})
  endif()
  add_custom_command(
    OUTPUT ${WORLDS_OUTPUT_DIR}/${world}.yaml ${WORLDS_OUTPUT_DIR}/${world}.pgm
    COMMAND build_world --log ${log} --out ${WORLDS_OUTPUT_DIR}/${world}
    DEPENDS build_world ${log}
    COMMENT "Building world ${world} from ${log}")
  list(APPEND RADISH_WORLD_FILES ${WORLDS_OUTPUT_DIR}/${world}.yaml ${WORLDS_OUTPUT_DIR}/${world}.pgm)
endforeach()
if(RADISH_WORLD_FILES)
  add_custom_target(radish_worlds ALL DEPENDS ${RADISH_WORLD_FILES})
endif()

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_log_world test/test_log_world.cpp)
  target_link_libraries(test_log_world wheelchair_sim_core gtest_main)
  # RADISH_INTEL_LOG is empty without the dataset: the test of the intel world skips then.
  target_compile_definitions(test_log_world PRIVATE WORLDS_DIR="${WORLDS_OUTPUT_DIR}"
    RADISH_INTEL_LOG="${RADISH_INTEL_LOG}" BUILD_WORLD="$<TARGET_FILE:build_world>")
  add_dependencies(test_log_world build_world)
  if(TARGET radish_worlds)
    add_dependencies(test_log_world radish_worlds)
  endif()
endif()

# --- 3D worlds and the small room (block owned by the OctoMap world) ---
# make_world builds a hand-made world from its text description (worlds/*.world.yaml).
add_executable(make_world tools/make_world_main.cpp)
target_link_libraries(make_world wheelchair_sim_core)
install(TARGETS make_world RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The small room as a 2D map and, furnished, as an OctoMap (only a .bt: a
# small_room_3d.yaml would be found first by the world loader).
set(WORLD_DESCRIPTIONS_DIR ${CMAKE_CURRENT_SOURCE_DIR}/worlds)
add_custom_command(
  OUTPUT ${WORLDS_OUTPUT_DIR}/small_room.yaml ${WORLDS_OUTPUT_DIR}/small_room.pgm
  COMMAND make_world --description ${WORLD_DESCRIPTIONS_DIR}/small_room.world.yaml
          --out-dir ${WORLDS_OUTPUT_DIR} --2d
  DEPENDS make_world ${WORLD_DESCRIPTIONS_DIR}/small_room.world.yaml
  COMMENT "Generating the small room (2D map)")
add_custom_command(
  OUTPUT ${WORLDS_OUTPUT_DIR}/small_room_3d.bt
  COMMAND make_world --description ${WORLD_DESCRIPTIONS_DIR}/small_room_3d.world.yaml
          --out-dir ${WORLDS_OUTPUT_DIR} --3d
  DEPENDS make_world ${WORLD_DESCRIPTIONS_DIR}/small_room_3d.world.yaml
  COMMENT "Generating the furnished small room (OctoMap)")
add_custom_target(small_room_worlds ALL DEPENDS
  ${WORLDS_OUTPUT_DIR}/small_room.yaml ${WORLDS_OUTPUT_DIR}/small_room.pgm ${WORLDS_OUTPUT_DIR}/small_room_3d.bt)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_worlds test/test_worlds.cpp)
  target_link_libraries(test_worlds wheelchair_sim_core gtest_main)
  target_compile_definitions(test_worlds PRIVATE WORLDS_DIR="${WORLDS_OUTPUT_DIR}"
    WORLD_DESCRIPTIONS_DIR="${WORLD_DESCRIPTIONS_DIR}" MAKE_WORLD="$<TARGET_FILE:make_world>")
  add_dependencies(test_worlds small_room_worlds make_world)
endif()

# --- ROS skin: Sim nodelet, run_circuit, rostest (block owned by the ROS side) ---
# The ROS skin sees ROS headers through its own targets only; the core above
# stays ROS-free. Messages are converted by wheelchair_hw's conversions library.
set(ROS_SKIN_INCLUDE_DIRS ${catkin_INCLUDE_DIRS})

# run_circuit: a circuit in lockstep, recorded to a bag, TUM files, picture.
add_executable(run_circuit tools/run_circuit_main.cpp)
target_include_directories(run_circuit PRIVATE ${ROS_SKIN_INCLUDE_DIRS})
target_link_libraries(run_circuit wheelchair_sim_core wheelchair_ros_conversions ${catkin_LIBRARIES})
install(TARGETS run_circuit RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The Sim nodelet (pluginlib export: nodelet_plugins.xml, declared in package.xml).
add_library(wheelchair_sim_nodelet src/ros/sim_nodelet.cpp)
target_include_directories(wheelchair_sim_nodelet PRIVATE ${ROS_SKIN_INCLUDE_DIRS})
target_link_libraries(wheelchair_sim_nodelet wheelchair_sim_core wheelchair_ros_conversions ${catkin_LIBRARIES})
install(TARGETS wheelchair_sim_nodelet
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# The simulator as the Hw nodelet's `sim` driver backend (driver_backends.xml,
# exported to wheelchair_hw's plugin class loader in package.xml).
add_library(wheelchair_sim_driver_backend src/ros/sim_driver_backend_plugin.cpp)
target_include_directories(wheelchair_sim_driver_backend PRIVATE ${ROS_SKIN_INCLUDE_DIRS})
target_link_libraries(wheelchair_sim_driver_backend wheelchair_sim_core ${catkin_LIBRARIES})
install(TARGETS wheelchair_sim_driver_backend
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES driver_backends.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # ROS-free: the map picture and the setup shared by run_circuit and the nodelet.
  catkin_add_gtest(test_sim_skin_core test/test_map_picture.cpp)
  target_link_libraries(test_sim_skin_core wheelchair_sim_core gtest_main)

  # run_circuit as a process, on the small room (no ROS master).
  catkin_add_gtest(test_run_circuit test/test_run_circuit.cpp)
  target_include_directories(test_run_circuit PRIVATE ${ROS_SKIN_INCLUDE_DIRS})
  target_link_libraries(test_run_circuit ${catkin_LIBRARIES} gtest_main)
  target_compile_definitions(test_run_circuit PRIVATE RUN_CIRCUIT="$<TARGET_FILE:run_circuit>")
  add_dependencies(test_run_circuit run_circuit)
  if(TARGET small_room_worlds)
    add_dependencies(test_run_circuit small_room_worlds)
  endif()

  # The nodelet in a manager, checked by a Python node.
  find_package(rostest REQUIRED)
  add_rostest(test/sim_nodelet.test DEPENDENCIES wheelchair_sim_nodelet)
  # The Hw nodelet (wheelchair_hw) on this package's sim driver backend.
  add_rostest_gtest(test_hw_sim_backend test/hw_sim_backend.test test/test_hw_sim_backend.cpp)
  target_include_directories(test_hw_sim_backend PRIVATE ${ROS_SKIN_INCLUDE_DIRS})
  target_link_libraries(test_hw_sim_backend ${catkin_LIBRARIES})
  add_dependencies(test_hw_sim_backend wheelchair_sim_driver_backend wheelchair_hw_nodelet)
  if(TARGET small_room_worlds)
    add_dependencies(tests small_room_worlds)
  endif()
endif()
# --- end of ROS skin ---

# --- benchmarks (sim_rtf is ROS- and MRPT-free so its RSS is the simulator's own) ---
add_executable(sim_rtf tools/sim_rtf_main.cpp)
target_link_libraries(sim_rtf wheelchair_sim_core)
find_package(mrpt-maps REQUIRED)
add_executable(sim_bench tools/sim_bench_main.cpp)
target_link_libraries(sim_bench wheelchair_sim_core mrpt::maps)

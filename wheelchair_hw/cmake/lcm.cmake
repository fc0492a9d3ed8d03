# LCM traffic and replay (issue #5): the HAL's raw traffic on LCM channels,
# LCM event logs, and the replay LiDAR and base backends. ROS-free.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LCM QUIET lcm)
if(NOT LCM_FOUND)
  # Debian's lcm.pc requires glib-2.0.pc (libglib2.0-dev); without it
  # pkg-config fails although the library and headers are there.
  find_path(LCM_INCLUDE_DIRS lcm/lcm.h)
  find_library(LCM_LIBRARIES lcm)
  if(LCM_INCLUDE_DIRS AND LCM_LIBRARIES)
    message(STATUS "LCM: pkg-config failed; using ${LCM_LIBRARIES}")
  else()
    message(WARNING "LCM not found (liblcm-dev): wheelchair_lcm and its tests are not built")
    return()
  endif()
endif()

add_library(wheelchair_lcm
  src/lcm/lcm_messages.cpp
  src/lcm/lcm_traffic.cpp
  src/lcm/lcm_log_writer.cpp
  src/lcm/lcm_log_reader.cpp
  src/lcm/lcm_can_transport.cpp
  src/lcm/lcm_base_driver.cpp
  src/lcm/replay_log_cursor.cpp
  src/lcm/replay_lidar_driver.cpp
  src/lcm/replay_can_transport.cpp
  src/lcm/replay_base_driver.cpp
)
target_include_directories(wheelchair_lcm PUBLIC ${LCM_INCLUDE_DIRS})
target_link_libraries(wheelchair_lcm PUBLIC wheelchair_rplidar wheelchair_can ${LCM_LIBRARIES})

install(TARGETS wheelchair_lcm
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_lcm
    test/test_lcm_messages.cpp
    test/test_lcm_log.cpp
    test/test_lcm_traffic.cpp
    test/test_lcm_replay.cpp)
  target_compile_definitions(test_lcm PRIVATE
    CAN_SIGNALS_YAML="${CMAKE_CURRENT_SOURCE_DIR}/config/can_signals.yaml")
  target_link_libraries(test_lcm wheelchair_lcm gtest_main)
endif()

# CAN drive base (issue #5): SocketCAN and SLCAN transports, the YAML signal
# map, diff-drive odometry, the motor commander and the BaseDriver. ROS-free.
add_library(wheelchair_can
  src/can/adapter_clock.cpp
  src/can/can_error_state.cpp
  src/can/can_socket_transport.cpp
  src/can/slcan_parser.cpp
  src/can/slcan_encoder.cpp
  src/can/slcan_transport.cpp
  src/can/can_signal.cpp
  src/can/signal_map.cpp
  src/can/diff_drive_odometry.cpp
  src/can/motor_commander.cpp
  src/can/can_base_driver.cpp
)
target_link_libraries(wheelchair_can wheelchair_model)

install(TARGETS wheelchair_can
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(FILES config/can_signals.yaml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/config)

if(CATKIN_ENABLE_TESTING)
  find_package(Threads REQUIRED)
  catkin_add_gtest(test_can
    test/test_can_socket_transport.cpp
    test/test_can_slcan.cpp
    test/test_can_adapter_clock.cpp
    test/test_can_signal_map.cpp
    test/test_can_odometry.cpp
    test/test_can_motor_commander.cpp
    test/test_can_base_driver.cpp)
  target_compile_definitions(test_can PRIVATE
    CAN_SIGNALS_YAML="${CMAKE_CURRENT_SOURCE_DIR}/config/can_signals.yaml")
  target_link_libraries(test_can wheelchair_can Threads::Threads util gtest_main)
endif()

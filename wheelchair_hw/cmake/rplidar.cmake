# RPLidar driver (issue #5): ROS-free serial port, protocol, decoder and driver.
find_package(Threads REQUIRED)

add_library(wheelchair_rplidar
  src/serial_port.cpp
  src/rplidar/rplidar_protocol.cpp
  src/rplidar/rplidar_decoder.cpp
  src/rplidar/rplidar_scan_builder.cpp
  src/rplidar/rplidar_stream_encoder.cpp
  src/rplidar/rplidar_driver.cpp
)
target_link_libraries(wheelchair_rplidar wheelchair_model Threads::Threads)

# Decoder speed and latency; prints one JSON line.
add_executable(rplidar_decoder_bench src/rplidar/rplidar_decoder_bench_main.cpp)
target_link_libraries(rplidar_decoder_bench wheelchair_rplidar)

install(TARGETS wheelchair_rplidar rplidar_decoder_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_rplidar_protocol test/test_rplidar_protocol.cpp)
  target_link_libraries(test_rplidar_protocol wheelchair_rplidar gtest_main)

  catkin_add_gtest(test_rplidar_decoder test/test_rplidar_decoder.cpp)
  target_link_libraries(test_rplidar_decoder wheelchair_rplidar gtest_main)

  catkin_add_gtest(test_rplidar_driver test/test_rplidar_driver.cpp)
  target_link_libraries(test_rplidar_driver wheelchair_rplidar util gtest_main)
endif()

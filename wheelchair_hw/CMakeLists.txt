cmake_minimum_required(VERSION 3.10)
project(wheelchair_hw)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES wheelchair_model yaml-cpp
)

include_directories(include)

# ROS-free core: types, chair model, sensor configuration, URDF.
add_library(wheelchair_model
  src/config_reader.cpp
  src/polygon.cpp
  src/placement_perimeter.cpp
  src/wheelchair_model.cpp
  src/sensor_config.cpp
  src/urdf_writer.cpp
  src/atomic_file.cpp
)
target_link_libraries(wheelchair_model yaml-cpp)

add_executable(write_urdf src/write_urdf_main.cpp)
target_link_libraries(write_urdf wheelchair_model)

install(TARGETS wheelchair_model write_urdf
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY include/${PROJECT_NAME}/ DESTINATION ${CATKIN_PACKAGE_INCLUDE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(URDFDOM REQUIRED urdfdom)
  catkin_add_gtest(test_wheelchair_model
    test/test_pose2d.cpp
    test/test_placement_perimeter.cpp
    test/test_sensor_config.cpp
    test/test_urdf_writer.cpp)
  target_include_directories(test_wheelchair_model PRIVATE ${URDFDOM_INCLUDE_DIRS})
  target_link_libraries(test_wheelchair_model wheelchair_model ${URDFDOM_LIBRARIES} gtest_main)
endif()

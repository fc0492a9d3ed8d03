cmake_minimum_required(VERSION 3.10)
project(slam_plugins)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
add_compile_options(-Wall -Wextra)

find_package(catkin REQUIRED COMPONENTS wheelchair_hw wheelchair_sim)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES slam_core
  CATKIN_DEPENDS wheelchair_hw
)

# ROS-free core: the interface, the shared bookkeeping and every backend
# (src/*.cpp and src/<backend>/*.cpp).
include_directories(include ${wheelchair_hw_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
file(GLOB SLAM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(slam_core ${SLAM_CORE_SOURCES})
target_link_libraries(slam_core ${wheelchair_hw_LIBRARIES})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(test_slam_core test/test_slam_backend_base.cpp test/test_slam_config.cpp)
  target_include_directories(test_slam_core PRIVATE ${wheelchair_sim_INCLUDE_DIRS})
  target_link_libraries(test_slam_core slam_core ${wheelchair_sim_LIBRARIES} gtest_main)
endif()

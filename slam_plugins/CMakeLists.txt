cmake_minimum_required(VERSION 3.10)
project(slam_plugins)
find_package(catkin REQUIRED)
catkin_package()

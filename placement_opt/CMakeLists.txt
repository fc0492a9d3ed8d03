cmake_minimum_required(VERSION 3.10)
project(placement_opt)
find_package(catkin REQUIRED)
catkin_package()

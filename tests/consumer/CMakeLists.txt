# A program of a user's own, built against an installed gaitdesign alone.
cmake_minimum_required(VERSION 3.25)
project(walk C)
find_package(gaitdesign 0.1 REQUIRED)
add_executable(walk walk.c)
target_link_libraries(walk PRIVATE gaitdesign::gaitdesign)

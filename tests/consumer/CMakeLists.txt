# A downstream project: finds the installed mopred package and links mopred::core.
cmake_minimum_required(VERSION 3.25)
project(mopred_consumer LANGUAGES CXX)
find_package(mopred REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mopred::core)

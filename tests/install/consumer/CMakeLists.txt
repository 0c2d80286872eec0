# A separate CMake project that uses an installed pickopt through find_package (tests/install/check.sh).
cmake_minimum_required(VERSION 3.25)
project(pickopt_consumer LANGUAGES CXX)
find_package(pickopt REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pickopt::core)

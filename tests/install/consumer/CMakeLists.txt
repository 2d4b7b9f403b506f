# A project outside dfcov that uses it as an integrator would: find_package on an installed
# tree, then the imported targets. Built and run by tests/install/install_and_consume.cmake.
cmake_minimum_required(VERSION 3.22)
project(dfcov_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# The version asked for; the test also asks for one the package must refuse.
set(DFCOV_CONSUMER_WANTS 0.1 CACHE STRING "dfcov version this project needs")
find_package(dfcov ${DFCOV_CONSUMER_WANTS} REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE dfcov::controller dfcov::drive)

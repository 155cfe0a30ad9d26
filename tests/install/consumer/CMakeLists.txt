# A program of someone else's that links an installed crashlab: configured
# with CMAKE_PREFIX_PATH at the install (tests/install/install_test.cmake).
cmake_minimum_required(VERSION 3.25)
project(crashlab_consumer LANGUAGES CXX)

find_package(crashlab 0.1 REQUIRED COMPONENTS sim estimation video)

add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE crashlab::sim crashlab::estimation crashlab::video)

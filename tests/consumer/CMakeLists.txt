# A project that uses an installed celkit (tests/install_test.sh configures it against a staged install).
cmake_minimum_required(VERSION 3.25)
project(celkit_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(celkit 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE celkit::celkit)

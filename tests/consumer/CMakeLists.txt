# A downstream project that uses an installed rbcshape: configure with
# -DCMAKE_PREFIX_PATH=<prefix> (tests/check_install.sh does).
cmake_minimum_required(VERSION 3.20)
project(rbcshape_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(rbcshape 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rbcshape::rbcshape)

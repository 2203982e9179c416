# A project outside flexlink's tree that uses the installed package: proves that
# `cmake --install` gives a working find_package(flexlink) with headers, library and dependencies.
cmake_minimum_required(VERSION 3.25)
project(flexlink_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(flexlink 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE flexlink::flexlink)

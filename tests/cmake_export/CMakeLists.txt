# A project outside cyclik that uses its installed package.
cmake_minimum_required(VERSION 3.16)
project(cyclik_consumer LANGUAGES CXX)
find_package(cyclik 0.1 REQUIRED COMPONENTS kinematics urdf)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cyclik::cyclik)

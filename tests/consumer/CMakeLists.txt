# A user's project: finds an installed wrinkle with find_package and uses it.
cmake_minimum_required(VERSION 3.22)
project(wrinkle_consumer LANGUAGES CXX)
find_package(wrinkle 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE wrinkle::wrinkle)

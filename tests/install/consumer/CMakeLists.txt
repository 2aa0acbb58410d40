# A user's own program built against an installed libanim through find_package(libanim).
cmake_minimum_required(VERSION 3.20)
project(libanim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(libanim REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE libanim::anim)

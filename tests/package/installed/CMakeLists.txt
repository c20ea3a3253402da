# An outside research code that uses the installed crush package.
cmake_minimum_required(VERSION 3.25)
project(crush_consumer_installed LANGUAGES CXX)
find_package(crush 0.1 CONFIG REQUIRED)
add_executable(consumer ../consumer.cpp)
target_link_libraries(consumer PRIVATE crush::crush)

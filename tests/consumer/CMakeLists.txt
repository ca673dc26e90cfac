# A separate project that uses the installed sca package, as a controller would.
cmake_minimum_required(VERSION 3.25)
project(sca_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(sca CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE sca::sca)

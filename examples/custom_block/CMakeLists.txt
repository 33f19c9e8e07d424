# An out-of-tree project with custom blocksim blocks: a program linked against the installed
# package, and the same blocks as a plugin. Build:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<blocksim prefix> && cmake --build build
cmake_minimum_required(VERSION 3.18)
project(custom_block LANGUAGES CXX)

# [tutorial-cmake]
find_package(blocksim CONFIG REQUIRED)

add_executable(custom_block_demo main.cpp rate_limited_lag.cpp stick_slip_mass.cpp)
target_link_libraries(custom_block_demo PRIVATE blocksim::blocksim)
target_compile_features(custom_block_demo PRIVATE cxx_std_17)

blocksim_add_plugin(custom_blocks plugin.cpp rate_limited_lag.cpp stick_slip_mass.cpp)
# [tutorial-cmake]

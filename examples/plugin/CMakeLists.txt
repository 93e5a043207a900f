# A block plugin built against an installed blocksim:
#   cmake -S examples/plugin -B build-plugin -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build build-plugin          # -> build-plugin/libroboblocks.so
#   blocksim run examples/plugin/motor_friction.xml --plugin build-plugin/libroboblocks.so
cmake_minimum_required(VERSION 3.22)
project(roboblocks LANGUAGES CXX)

find_package(blocksim REQUIRED)
blocksim_add_block_library(roboblocks SOURCES smooth_friction.cpp dc_motor.cpp)

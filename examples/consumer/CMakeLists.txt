# A program that uses an installed blocksim: configure with
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<install prefix>
cmake_minimum_required(VERSION 3.22)
project(blocksim_consumer LANGUAGES CXX)

find_package(blocksim REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE blocksim::blocksim)

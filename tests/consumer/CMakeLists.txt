# A downstream project that uses an *installed* fxsmc (like {fmt}'s consumption tests):
#   cmake -S tests/consumer -B B -DCMAKE_PREFIX_PATH=P && cmake --build B && B/fxsmc_consumer CONFIG
# tests/consumer.sh installs the build into a temporary P and runs this (CTest Install.Consumer).
cmake_minimum_required(VERSION 3.25)
project(fxsmc_consumer LANGUAGES CXX)

find_package(fxsmc 0.1 CONFIG REQUIRED)

add_executable(fxsmc_consumer main.cpp)
target_link_libraries(fxsmc_consumer PRIVATE fxsmc::fxsmc)

# A separate project that uses an installed Kerb the way a C++ user would:
#   cmake -S tests/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=<Kerb's install prefix>
cmake_minimum_required(VERSION 3.25)
project(kerb_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Kerb 0.1 REQUIRED)
add_executable(kerb_consumer main.cpp)
target_link_libraries(kerb_consumer PRIVATE Kerb::env Kerb::ppo)

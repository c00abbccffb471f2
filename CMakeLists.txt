cmake_minimum_required(VERSION 3.25)
project(passiflight VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(PF_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(PF_BUILD_TESTS "Build the test suite" ON)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

# Warnings and sanitizers travel with targets through this interface library, never as global flags.
add_library(pf_warnings INTERFACE)
target_compile_options(pf_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(PF_SANITIZE)
  target_compile_options(pf_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(pf_warnings INTERFACE -fsanitize=address,undefined)
endif()

# Where shipped data (profiles, missions, launch files, DDS XML) lives; services resolve names against it.
set(PF_DATA_DIR ${CMAKE_SOURCE_DIR})

add_subdirectory(common)
add_subdirectory(sim)
add_subdirectory(idl)
add_subdirectory(services)
add_subdirectory(tools)

if(PF_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

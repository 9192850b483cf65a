# SPDX-License-Identifier: BSD-3-Clause
# A project that uses an installed dexplan through find_package(dexplan). Build it with
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<dexplan install prefix>
cmake_minimum_required(VERSION 3.22)
project(dexplan_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(dexplan REQUIRED)

add_executable(kinematics_example ../kinematics_example.cc)
target_link_libraries(kinematics_example PRIVATE dexplan::planning)

add_executable(plan_example ../plan_example.cc)
target_link_libraries(plan_example PRIVATE dexplan::planning dexplan::plan_validator)

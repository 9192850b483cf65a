# SPDX-License-Identifier: BSD-3-Clause
add_executable(kinematics_example kinematics_example.cc)
target_link_libraries(kinematics_example PRIVATE dexplan::core dexplan_compile_options)

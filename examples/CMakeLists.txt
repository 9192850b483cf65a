# SPDX-License-Identifier: BSD-3-Clause
add_executable(kinematics_example kinematics_example.cc)
target_link_libraries(kinematics_example PRIVATE dexplan::core dexplan_compile_options)
add_executable(plan_example plan_example.cc)
target_link_libraries(plan_example PRIVATE dexplan::planning dexplan::plan_validator
                                           dexplan_compile_options)

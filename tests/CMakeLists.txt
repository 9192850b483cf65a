# SPDX-License-Identifier: BSD-3-Clause
include(GoogleTest)

# One test executable per module; tests/<module>/<unit>_test.cc.
function(dexplan_add_tests name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gmock GTest::gtest_main
                                        dexplan_compile_options)
  target_compile_definitions(${name} PRIVATE
    DEXPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DEXPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endfunction()

dexplan_add_tests(dexplan_core_tests
  SOURCES
    core/config_node_test.cc
    core/coupled_joints_test.cc
    core/hand_loader_test.cc
    core/hand_model_test.cc
    core/object_model_test.cc
    core/option_table_test.cc
    core/problem_test.cc
    core/random_test.cc
    core/ray_triangle_test.cc
    core/se3_test.cc
    core/triangle_bvh_test.cc
  DEPS dexplan::core fmt::fmt)

dexplan_add_tests(dexplan_solvers_tests
  SOURCES
    solvers/dense_lp_test.cc
    solvers/finger_ik_test.cc
    solvers/gs_projection_test.cc
    solvers/heat_geodesic_test.cc
    solvers/ipopt_finger_ik_test.cc
    solvers/ipopt_nlp_test.cc
    solvers/solver_status_test.cc
    solvers/surface_path_test.cc
  DEPS dexplan::solvers PkgConfig::IPOPT fmt::fmt)

dexplan_add_tests(dexplan_grasp_tests
  SOURCES
    grasp/contact_model_test.cc
    grasp/force_closure_lp_test.cc
    grasp/force_closure_test.cc
    grasp/grasp_io_test.cc
    grasp/quality_test.cc
    grasp/wrench_test.cc
  DEPS dexplan::grasp PkgConfig::IPOPT Qhull::qhull_r fmt::fmt)

dexplan_add_tests(dexplan_planning_tests
  SOURCES
    planning/collision_test.cc
    planning/configuration_test.cc
    planning/dmp_planner_test.cc
    planning/edge_decomposer_test.cc
    planning/finger_motion_test.cc
    planning/five_finger_test.cc
    planning/goal_region_test.cc
    planning/local_paths_test.cc
    planning/manipulation_graph_test.cc
    planning/motion_sequences_test.cc
    planning/node_sampler_test.cc
    planning/plan_postprocess_test.cc
    planning/plan_test.cc
    planning/plan_validator_test.cc
    planning/planner_options_io_test.cc
    planning/planner_status_test.cc
    planning/planner_test.cc
    planning/problem_checks_test.cc
    planning/sample_pool_test.cc
    planning/validity_test.cc
  DEPS dexplan::planning dexplan::plan_validator fmt::fmt)

dexplan_add_tests(dexplan_bench_tests
  SOURCES
    bench/bench_config_test.cc
    bench/bench_report_test.cc
    bench/bench_runner_test.cc
    bench/problem_generator_test.cc
    bench/run_list_test.cc
    bench/run_record_test.cc
  DEPS dexplan::bench)

dexplan_add_tests(dexplan_cli_tests
  SOURCES
    apps/cli_test.cc
    apps/inspect_command_test.cc
    apps/plan_command_test.cc
    apps/quality_command_test.cc
    apps/validate_command_test.cc
    bench/bench_command_test.cc
  DEPS dexplan::cli nlohmann_json::nlohmann_json)

# The plan viewer: scene, JSON, HTML, and `dexplan view` in-process.
dexplan_add_tests(dexplan_viewer_tests
  SOURCES
    viewer/plan_viewer_test.cc
    viewer/view_command_test.cc
  DEPS dexplan::viewer dexplan::cli nlohmann_json::nlohmann_json)

# The bad-input cases of tests/errors/cases.yaml (also the table of docs/errors.md).
dexplan_add_tests(dexplan_errors_tests
  SOURCES
    errors/determinism_test.cc
    errors/error_cases_test.cc
    errors/limits_test.cc
    errors/signal_test.cc
  DEPS dexplan::cli fmt::fmt)
# The determinism and signal tests run the real executable.
add_dependencies(dexplan_errors_tests dexplan)

# The real executable, end to end.
add_test(NAME dexplan_version COMMAND dexplan --version)
set_tests_properties(dexplan_version PROPERTIES PASS_REGULAR_EXPRESSION "dexplan ${PROJECT_VERSION}")
foreach(problem sphere_reorientation box_reorientation pencil_inverting five_finger_sphere)
  add_test(NAME dexplan_inspect_${problem}
           COMMAND dexplan inspect ${PROJECT_SOURCE_DIR}/configs/problems/${problem}.yaml)
endforeach()
# The non-star-shaped mesh problems of issue K: every check passes at the start and the goal,
# and the shipped meshes are what scripts/make_mesh.py writes.
foreach(problem l_block_quarter_turn torus_ring_tilt)
  add_test(NAME dexplan_inspect_check_${problem}
           COMMAND dexplan inspect --check ${PROJECT_SOURCE_DIR}/configs/problems/${problem}.yaml)
endforeach()
add_test(NAME make_mesh_reproduces_shipped_meshes
         COMMAND bash -c "set -e; d=$(mktemp -d); \
           python3 ${PROJECT_SOURCE_DIR}/scripts/make_mesh.py l-block $d/l.off; \
           python3 ${PROJECT_SOURCE_DIR}/scripts/make_mesh.py torus $d/t.off; \
           cmp $d/l.off ${PROJECT_SOURCE_DIR}/configs/meshes/l_block.off; \
           cmp $d/t.off ${PROJECT_SOURCE_DIR}/configs/meshes/torus_ring.off; rm -r $d")
add_test(NAME dexplan_bad_input_exit_code
         COMMAND dexplan inspect ${PROJECT_SOURCE_DIR}/tests/data/problems/unknown_key.yaml)
set_tests_properties(dexplan_bad_input_exit_code PROPERTIES WILL_FAIL TRUE)
add_test(NAME kinematics_example
         COMMAND kinematics_example ${PROJECT_SOURCE_DIR}/configs/problems/box_reorientation.yaml)
set_tests_properties(kinematics_example PROPERTIES PASS_REGULAR_EXPRESSION "radial point along")
# The planner example: plan the sphere (fixed seed), validate the plan; exit code 0 only when
# solved and valid.
add_test(NAME plan_example_sphere
         COMMAND plan_example ${PROJECT_SOURCE_DIR}/configs/problems/sphere_reorientation.yaml 1)
set_tests_properties(plan_example_sphere PROPERTIES TIMEOUT 120)
# A missing problem file is bad input: exactly exit code 2, and the message names the file.
add_test(NAME plan_example_missing_file_exit_code
         COMMAND sh -c "out=$(\"$0\" \"$1\" 2>&1); code=$?; echo \"$out\"; \
                        test $code -eq 2 && echo \"$out\" | grep -q -F \"$1\""
                 $<TARGET_FILE:plan_example> ${PROJECT_SOURCE_DIR}/tests/data/problems/missing.yaml)
# dexplan bench end to end (tests/bench/*.sh; each script's last line says it got to the end):
# the smoke benchmark and its outputs (OMPL logs through ompl_benchmark_statistics), two
# shards through GNU parallel merged = the whole run, SIGINT then --resume.
foreach(name bench_smoke bench_shard_merge bench_interrupt_resume)
  add_test(NAME ${name}
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/bench/${name}_test.sh
                   $<TARGET_FILE:dexplan> ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/${name})
  set_tests_properties(${name} PROPERTIES PASS_REGULAR_EXPRESSION "${name}: passed"
                                          TIMEOUT 300)
endforeach()
# The short planner soak (scripts/soak.sh): random problems of every object class, a few
# seeds each with a short limit; fails on a crash, a hang or an invalid plan. The slack of one
# limit on the wall-time bound catches a planner that does not stop; the strict bound is the
# long soak's (docs/BENCHMARKS.md, "Soak on random objects").
# Not in sanitizer builds: there the planner runs 10-20x slower, so the same wall-clock
# limits would test the machine, not the planner (docs/errors.md, "Sanitizers").
if(NOT DEXPLAN_SANITIZE)
  add_test(NAME soak_short
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/soak.sh --dexplan $<TARGET_FILE:dexplan>
                   --out ${PROJECT_BINARY_DIR}/soak_short --problems 12 --seeds 2 --time-limit 4
                   --slack 4)
  set_tests_properties(soak_short PROPERTIES PASS_REGULAR_EXPRESSION "soak: passed" TIMEOUT 600)
endif()
# cmake --install, then a separate project builds against the installed package.
add_test(NAME install_and_find_package
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/install_test.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
# The script fails on the first failed step; its last line says it got to the end.
set_tests_properties(install_and_find_package PROPERTIES
                     PASS_REGULAR_EXPRESSION "install_test: passed" TIMEOUT 300)
# The plan viewer in a real browser (label `browser`): `dexplan plan --html` writes the sphere
# plan's page, then headless Debian chromium (playwright-core, third_party/web) opens it from
# file:// with the network blocked; screenshots go to viewer_screenshots/ in the build dir.
add_test(NAME viewer_sphere_page
         COMMAND dexplan plan ${PROJECT_SOURCE_DIR}/configs/problems/sphere_reorientation.yaml
                 --seed 1 --quiet --out ${PROJECT_BINARY_DIR}/viewer_sphere_plan.json
                 --html ${PROJECT_BINARY_DIR}/viewer_sphere_plan.html)
set_tests_properties(viewer_sphere_page PROPERTIES FIXTURES_SETUP viewer_sphere_page
                     LABELS browser TIMEOUT 120)
find_program(DEXPLAN_NODE node)
if(NOT DEXPLAN_NODE)
  message(FATAL_ERROR "The viewer's browser test needs node (Node.js 20); run scripts/setup.sh")
endif()
add_test(NAME viewer_browser_sphere
         COMMAND ${DEXPLAN_NODE} ${PROJECT_SOURCE_DIR}/tests/viewer/browser_test.js
                 ${PROJECT_BINARY_DIR}/viewer_sphere_plan.html
                 ${PROJECT_BINARY_DIR}/viewer_screenshots)
set_tests_properties(viewer_browser_sphere PROPERTIES FIXTURES_REQUIRED viewer_sphere_page
                     LABELS browser TIMEOUT 180 PASS_REGULAR_EXPRESSION "browser_test: passed")
# `dexplan view` on a plan file that does not exist: exactly exit code 2, naming the file.
add_test(NAME dexplan_view_missing_plan_exit_code
         COMMAND sh -c "out=$(\"$0\" view \"$1\" --problem \"$2\" -o \"$3\" 2>&1); code=$?; \
                        echo \"$out\"; test $code -eq 2 && echo \"$out\" | grep -q -F \"$1\""
                 $<TARGET_FILE:dexplan> ${PROJECT_SOURCE_DIR}/tests/data/missing_plan.json
                 ${PROJECT_SOURCE_DIR}/configs/problems/sphere_reorientation.yaml
                 ${PROJECT_BINARY_DIR}/missing_plan.html)
# The Python module's pytest suites (tests/python, docs/python.md), one CTest test per file,
# run by Debian's python3 on the build tree's package.
if(DEXPLAN_BUILD_PYTHON)
  foreach(suite problem planning quality errors examples stubs)
    add_test(NAME python_${suite}
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${PROJECT_SOURCE_DIR}/tests/python/test_${suite}.py)
    set_tests_properties(python_${suite} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;DEXPLAN_CLI=$<TARGET_FILE:dexplan>;PYTHONDONTWRITEBYTECODE=1"
      TIMEOUT 600)
  endforeach()
endif()

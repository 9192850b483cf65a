# SPDX-License-Identifier: BSD-3-Clause
# Bad-input cases: each runs `dexplan ARGS` (paths relative to the source tree; {tmp} is a
# scratch folder) and must give exactly this exit code and this stderr (without its final
# newline), and stdout must contain stdout_contains when given. tests/errors/
# error_cases_test.cc runs them; docs/errors.md's table is generated from this list.
- id: problem_missing_file
  input: "a problem file that does not exist"
  args: ["inspect", "tests/data/bad/problems/no_such_problem.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/no_such_problem.yaml: cannot open file"
- id: problem_invalid_yaml
  input: "not YAML (an unclosed list)"
  args: ["inspect", "tests/data/bad/problems/invalid_yaml.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/invalid_yaml.yaml:4: invalid YAML: end of sequence flow not found"
- id: problem_empty
  input: "an empty file"
  args: ["inspect", "tests/data/bad/problems/empty.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/empty.yaml: expected a YAML map, got an empty document"
- id: problem_top_level_list
  input: "a list instead of a map"
  args: ["inspect", "tests/data/bad/problems/top_level_list.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/top_level_list.yaml:2: (top level): expected a map with keys name, hand, object, start, goal, got a list"
- id: problem_missing_key
  input: "a required key missing (`goal`)"
  args: ["inspect", "tests/data/bad/problems/missing_goal.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/missing_goal.yaml:2: goal: missing required key 'goal'"
- id: problem_unknown_key
  input: "an unknown key"
  args: ["inspect", "tests/data/bad/problems/unknown_key.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/unknown_key.yaml:22: time_limit: unknown key 'time_limit' (allowed here: name, description, hand, object, start, goal, contact_tolerance)"
- id: problem_duplicate_key
  input: "a key given twice"
  args: ["inspect", "tests/data/bad/problems/duplicate_key.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/duplicate_key.yaml:22: name: duplicate key"
- id: problem_wrong_type
  input: "a string where a number goes"
  args: ["inspect", "tests/data/bad/problems/radius_not_a_number.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/radius_not_a_number.yaml:6: object.radius: expected a finite number, got 'big'"
- id: problem_nan
  input: "NaN"
  args: ["inspect", "tests/data/bad/problems/radius_nan.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/radius_nan.yaml:6: object.radius: expected a finite number, got '.nan'"
- id: problem_inf
  input: "an infinite coordinate"
  args: ["inspect", "tests/data/bad/problems/pose_inf.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/pose_inf.yaml:9: start.object_pose.xyz[2]: expected a finite number, got '.inf'"
- id: problem_number_overflow
  input: "a number beyond double range (1e999)"
  args: ["inspect", "tests/data/bad/problems/radius_overflow.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/radius_overflow.yaml:6: object.radius: expected a finite number, got '1e999'"
- id: problem_negative_size
  input: "a negative radius"
  args: ["inspect", "tests/data/bad/problems/radius_negative.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/radius_negative.yaml:6: object.radius: expected a positive number (m), got '-0.035'"
- id: problem_zero_size
  input: "a zero box edge"
  args: ["inspect", "tests/data/bad/problems/box_zero_size.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/box_zero_size.yaml:6: object.size: expected a list of 3 positive numbers (m), got '[0.05, 0, 0.05]'"
- id: problem_unknown_shape
  input: "an unknown object shape"
  args: ["inspect", "tests/data/bad/problems/unknown_shape.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/unknown_shape.yaml:5: object.shape: expected one of sphere, box, pencil, cylinder, mesh, got 'torus'"
- id: problem_contact_off_surface
  input: "a contact 15 mm off the surface"
  args: ["inspect", "tests/data/bad/problems/contact_off_surface.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/contact_off_surface.yaml:11: start.grasp.east.point: expected a point on the object surface (within contact_tolerance = 0.0005 m), got one 0.015 m away (closest surface point [0.035, 0, 0])"
- id: problem_unknown_finger
  input: "a finger the hand does not have"
  args: ["inspect", "tests/data/bad/problems/unknown_finger.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/unknown_finger.yaml:14: start.grasp.thumb: unknown finger 'thumb' (the hand's fingers: east, north, west, south)"
- id: problem_quaternion_not_unit
  input: "a quaternion that is not unit"
  args: ["inspect", "tests/data/bad/problems/quaternion_not_unit.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/quaternion_not_unit.yaml:9: start.object_pose.quat: expected a unit quaternion [w, x, y, z], got '[1, 0, 0.5, 0]'"
- id: problem_zero_tolerance
  input: "`contact_tolerance: 0`"
  args: ["inspect", "tests/data/bad/problems/contact_tolerance_zero.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/contact_tolerance_zero.yaml:22: contact_tolerance: expected a positive number (m), got '0'"
- id: problem_start_equals_goal
  input: "the goal is the start"
  args: ["inspect", "tests/data/bad/problems/start_equals_goal.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/start_equals_goal.yaml:15: goal: expected a goal that differs from the start (object pose or grasp), got the start itself: nothing to plan"
- id: problem_goal_region_holds_start
  input: "a goal without a grasp whose region holds the start pose"
  args: ["inspect", "tests/data/bad/problems/goal_region_holds_start.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/goal_region_holds_start.yaml:15: goal: expected a goal region without the start's object pose (with no goal.grasp, any grasp there is a goal), got the start itself: nothing to plan"
- id: problem_start_grasp_and_q
  input: "a start with both `grasp` and `q_deg`"
  args: ["inspect", "tests/data/bad/problems/start_grasp_and_q.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/start_grasp_and_q.yaml:15: start.q_deg: expected the start's contacts (grasp) or its joint angles (q or q_deg), got both grasp and q_deg"
- id: problem_start_no_grasp_no_q
  input: "a start with neither `grasp` nor `q`"
  args: ["inspect", "tests/data/bad/problems/start_no_grasp_no_q.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/start_no_grasp_no_q.yaml:8: start: expected the start's contacts (grasp) or its joint angles (q or q_deg), got neither"
- id: problem_start_q_wrong_length
  input: "2 joint angles for a 3-joint finger"
  args: ["inspect", "tests/data/bad/problems/start_q_wrong_length.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/start_q_wrong_length.yaml:12: start.q_deg.north: expected 3 joint angles in deg for finger north (abduction, proximal, distal), got 2"
- id: problem_start_q_out_of_limits
  input: "a joint angle outside its limits"
  args: ["inspect", "tests/data/bad/problems/start_q_out_of_limits.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/start_q_out_of_limits.yaml:12: start.q_deg.north[2]: expected finger north's joint distal within its limits [0, 135] deg, got '140'"
- id: problem_start_q_off_surface
  input: "joint angles that put a fingertip 8.8 mm inside the object"
  args: ["inspect", "tests/data/bad/problems/start_q_off_surface.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/start_q_off_surface.yaml:12: start.q_deg.north: expected finger north's fingertip on the object surface (within contact_tolerance = 0.0005 m), got it 0.00879 m away (fingertip [0, 0.0187653, -0.0181853], closest surface point [0, 0.0254673, -0.0238754], object frame)"
- id: problem_contact_unknown_frame
  input: "a contact in an unknown frame"
  args: ["inspect", "tests/data/bad/problems/contact_unknown_frame.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/contact_unknown_frame.yaml:11: start.grasp.east.frame: expected one of object, world, got 'palm'"
- id: problem_goal_region_position_zero
  input: "a goal position tolerance of 0"
  args: ["inspect", "tests/data/bad/problems/goal_region_position_zero.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/goal_region_position_zero.yaml:17: goal.region.position: expected a positive number (m), got '0'"
- id: problem_goal_region_orientation_negative
  input: "a negative goal orientation tolerance"
  args: ["inspect", "tests/data/bad/problems/goal_region_orientation_negative.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/goal_region_orientation_negative.yaml:17: goal.region.orientation_deg: expected a number in (0, 180] (deg), got '-10'"
- id: problem_goal_region_free_axis_not_unit
  input: "a free axis that is not unit"
  args: ["inspect", "tests/data/bad/problems/goal_region_free_axis_not_unit.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/goal_region_free_axis_not_unit.yaml:17: goal.region.free_axis: expected a unit vector (norm 1 to within 1e-6), got norm 2"
- id: hand_missing_file
  input: "a hand file that does not exist"
  args: ["inspect", "tests/data/bad/problems/hand_missing.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/hand_missing.yaml:3: hand: expected the path of an existing hand file (tests/data/bad/problems/no_such_hand.yaml not found), got 'no_such_hand.yaml'"
- id: hand_limits_reversed
  input: "joint limits with lower > upper"
  args: ["inspect", "tests/data/bad/problems/hand_limits_reversed.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/limits_reversed.yaml:21: fingers[0].joints[1].limits_deg: expected [lower, upper] with lower <= upper, got '[90, -45]'"
- id: hand_axis_zero
  input: "a zero joint axis"
  args: ["inspect", "tests/data/bad/problems/hand_axis_zero.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/axis_zero.yaml:13: fingers[0].joints[0].axis: expected a nonzero axis vector, got '[0, 0, 0]'"
- id: hand_negative_radius
  input: "a negative capsule radius"
  args: ["inspect", "tests/data/bad/problems/hand_capsule_radius_negative.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/capsule_radius_negative.yaml:15: fingers[0].joints[0].capsule.radius: expected a finite radius >= 0 (m), got '-0.009'"
- id: hand_duplicate_finger
  input: "two fingers with one name"
  args: ["inspect", "tests/data/bad/problems/hand_duplicate_finger.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/duplicate_finger.yaml:34: fingers[1].name: expected a finger name not used by another finger, got 'east'"
- id: hand_no_fingers
  input: "no fingers"
  args: ["inspect", "tests/data/bad/problems/hand_no_fingers.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/no_fingers.yaml:8: fingers: expected a non-empty list of fingers, got '[]'"
- id: hand_wrong_type
  input: "a number where the joint list goes"
  args: ["inspect", "tests/data/bad/problems/hand_joints_not_a_list.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/joints_not_a_list.yaml:36: fingers[1].joints: expected a list, got '3'"
- id: hand_nan
  input: "a NaN tip length"
  args: ["inspect", "tests/data/bad/problems/hand_tip_length_nan.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/tip_length_nan.yaml:33: fingers[0].tip.length: expected a finite number, got '.nan'"
- id: hand_tip_radius_negative
  input: "a negative fingertip radius"
  args: ["inspect", "tests/data/bad/problems/hand_tip_radius_negative.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/tip_radius_negative.yaml:34: fingers[0].tip.radius: expected a finite number >= 0, got '-0.008'"
- id: urdf_missing
  input: "a URDF file that does not exist"
  args: ["inspect", "tests/data/bad/problems/hand_missing_urdf.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/hands/missing_urdf.yaml:2: urdf: tests/data/hands/no_such_hand.urdf: cannot open file"
- id: urdf_malformed
  input: "a URDF that is not XML"
  args: ["inspect", "tests/data/bad/problems/hand_malformed_urdf.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/hands/malformed_urdf.yaml:3: urdf: tests/data/bad/hands/malformed.urdf: invalid URDF: Error reading end tag."
- id: mesh_missing
  input: "a mesh file that does not exist"
  args: ["inspect", "tests/data/bad/problems/mesh_missing.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_missing.yaml:6: object.file: tests/data/bad/meshes/no_such_mesh.stl: cannot open mesh file (no such file)"
- id: mesh_empty
  input: "an empty mesh file"
  args: ["inspect", "tests/data/bad/problems/mesh_empty.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_empty.yaml:6: object.file: tests/data/bad/meshes/empty.stl: cannot read mesh file: File is empty"
- id: mesh_not_a_mesh
  input: "a text file named .stl"
  args: ["inspect", "tests/data/bad/problems/mesh_not_a_mesh.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_not_a_mesh.yaml:6: object.file: tests/data/bad/meshes/not_a_mesh.stl: cannot read mesh file: Failed to determine STL storage representation for tests/data/bad/meshes/not_a_mesh.stl."
- id: mesh_open
  input: "an open mesh (a face missing)"
  args: ["inspect", "tests/data/bad/problems/mesh_open_tetra.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_open_tetra.yaml:6: object.file (tests/data/bad/meshes/open_tetra.obj): the mesh is open: edge (1, 2) is used only by triangle 0, expected a closed surface (every edge shared by exactly 2 triangles)"
- id: mesh_off_malformed
  input: "an OFF file whose face names a vertex it does not have"
  args: ["inspect", "tests/data/bad/problems/mesh_off_bad_face.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_off_bad_face.yaml:6: object.file: tests/data/bad/meshes/face_index_out_of_range.off:11: expected face 3: vertex indices in [0, 4) (the file has 4 vertices), got '4'"
- id: mesh_non_manifold
  input: "an edge shared by three triangles"
  args: ["inspect", "tests/data/bad/problems/mesh_non_manifold.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_non_manifold.yaml:6: object.file (tests/data/bad/meshes/non_manifold.obj): the mesh is non-manifold: edge (0, 2) is shared by 3 triangles (faces 0, 1, 4, ...), expected exactly 2"
- id: mesh_misoriented
  input: "inconsistently oriented triangles"
  args: ["inspect", "tests/data/bad/problems/mesh_misoriented.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_misoriented.yaml:6: object.file (tests/data/bad/meshes/misoriented.obj): inconsistent orientation: triangles 0 and 3 both traverse edge 1 -> 2; adjacent triangles must list a shared edge in opposite directions"
- id: mesh_degenerate
  input: "a zero-area triangle"
  args: ["inspect", "tests/data/bad/problems/mesh_degenerate.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_degenerate.yaml:6: object.file (tests/data/bad/meshes/degenerate.obj): triangle 4 (0, 4, 2) is degenerate (zero area, vertices collinear)"
- id: quality_normal_not_unit
  input: "a normal that is not unit"
  args: ["quality", "--contacts", "tests/data/bad/quality/normal_not_unit.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/normal_not_unit.yaml:2: normals[2]: expected a unit vector (length 1 to within 0.001), got length 0.860233"
- id: quality_mu_negative
  input: "a negative friction coefficient"
  args: ["quality", "--contacts", "tests/data/bad/quality/mu_negative.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/mu_negative.yaml:3: mu: expected a number >= 0, got -0.5"
- id: quality_count_mismatch
  input: "3 points, 2 normals"
  args: ["quality", "--contacts", "tests/data/bad/quality/count_mismatch.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/count_mismatch.yaml:2: normals: expected 3 rows (one per point), got 2"
- id: quality_json_wrong_type
  input: "a string in a JSON normal"
  args: ["quality", "--contacts", "tests/data/bad/quality/normal_not_a_number.json"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/normal_not_a_number.json: normals[1]: expected a number, got \"up\""
- id: quality_json_number_overflow
  input: "a number beyond double range (1e999)"
  args: ["quality", "--contacts", "tests/data/bad/quality/number_overflow.json"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/number_overflow.json: invalid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'"
- id: quality_json_truncated
  input: "truncated JSON"
  args: ["quality", "--contacts", "tests/data/bad/quality/truncated.json"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/truncated.json: invalid JSON at byte 72: [json.exception.parse_error.101] parse error at line 2, column 1: syntax error while parsing object - unexpected end of input; expected '}'"
- id: quality_point_off_surface
  input: "a contact off the object's surface"
  args: ["quality", "--object", "configs/problems/sphere_reorientation.yaml", "--contacts", "tests/data/bad/quality/point_off_surface.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/point_off_surface.yaml: points[0]: contact 0 is 0.015 m from the surface of sphere (tolerance 0.0005 m)"
- id: quality_csv_bad_header
  input: "a CSV header with an incomplete contact group"
  args: ["quality", "--csv", "tests/data/bad/quality/bad_header.csv", "--out", "{tmp}/out.csv"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/quality/bad_header.csv:1: expected the header id,model,mu,edges,gamma,rho,cx,cy,cz,p1x,p1y,p1z,n1x,n1y,n1z,... (with 1 or more contact groups), got 12 columns"
- id: quality_csv_bad_row
  input: "a CSV row with edges = 2 (the other rows are computed)"
  args: ["quality", "--csv", "tests/data/bad/quality/bad_row.csv", "--out", "{tmp}/out.csv", "--no-eps-linf"]
  exit: 2
  stderr: "dexplan quality: 1/2 rows, 0 failed\ndexplan: error: tests/data/bad/quality/bad_row.csv:3: edges: expected an integer >= 3, got 2\ndexplan quality: 2/2 rows, 1 failed\ndexplan: error: tests/data/bad/quality/bad_row.csv: 1 of 2 rows failed (listed above; their output rows have status error); the other results are in {tmp}/out.csv"
- id: cli_no_command
  input: "no subcommand"
  args: []
  exit: 2
  stderr: "dexplan: error: A subcommand is required\nRun 'dexplan --help' for usage."
- id: cli_unknown_command
  input: "an unknown subcommand"
  args: ["frobnicate"]
  exit: 2
  stderr: "dexplan: error: unknown command 'frobnicate' (commands: inspect, quality, plan, validate, view, bench, generate)\nRun 'dexplan --help' for usage."
- id: cli_unknown_option
  input: "an unknown option"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--bogus"]
  exit: 2
  stderr: "dexplan: error: The following argument was not expected: --bogus\nRun 'dexplan --help' for usage."
- id: cli_missing_argument
  input: "`plan` without a problem"
  args: ["plan"]
  exit: 2
  stderr: "dexplan: error: problem is required\nRun 'dexplan --help' for usage."
- id: cli_time_limit_zero
  input: "`--time-limit 0`"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--time-limit", "0"]
  exit: 2
  stderr: "dexplan: error: --time-limit: expected a positive number of seconds, got 0"
- id: cli_time_limit_negative
  input: "`--time-limit -1`"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--time-limit", "-1"]
  exit: 2
  stderr: "dexplan: error: --time-limit: expected a positive number of seconds, got -1"
- id: cli_time_limit_nan
  input: "`--time-limit nan`"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--time-limit", "nan"]
  exit: 2
  stderr: "dexplan: error: --time-limit: expected a positive number of seconds, got nan"
- id: cli_time_limit_text
  input: "`--time-limit abc`"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--time-limit", "abc"]
  exit: 2
  stderr: "dexplan: error: Could not convert: --time-limit = abc\nRun 'dexplan --help' for usage."
- id: cli_seed_negative
  input: "`--seed -1`"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--seed", "-1"]
  exit: 2
  stderr: "dexplan: error: --seed: expected an integer in [0, 2^64), got '-1'\nRun 'dexplan --help' for usage."
- id: cli_seed_overflow
  input: "`--seed 18446744073709551616` (2^64)"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--seed", "18446744073709551616"]
  exit: 2
  stderr: "dexplan: error: --seed: expected an integer in [0, 2^64), got '18446744073709551616'\nRun 'dexplan --help' for usage."
- id: cli_unknown_planner
  input: "`--planner rrt`"
  args: ["plan", "configs/problems/sphere_reorientation.yaml", "--planner", "rrt"]
  exit: 2
  stderr: "dexplan: error: --planner: rrt not in {dmp,classic}\nRun 'dexplan --help' for usage."
- id: cli_quality_no_input
  input: "`quality` without contacts or CSV"
  args: ["quality"]
  exit: 2
  stderr: "dexplan: error: quality: expected --contacts FILE (or --csv IN.csv --out OUT.csv)"
- id: plan_start_not_force_closure
  input: "a start grasp that is not force closure"
  args: ["plan", "tests/data/bad/problems/start_not_force_closure.yaml", "--quiet"]
  exit: 1
  stderr: "dexplan: no plan: invalid_start"
  stdout_contains: "status      invalid_start (invalid start: force_closure: the grasp is not force closure (d* = -0.0461))"
- id: plan_start_two_fingers
  input: "a start grasp with two of the four fingers (the DMP planner explores GS_n)"
  args: ["plan", "tests/data/bad/problems/start_two_fingers.yaml", "--quiet"]
  exit: 1
  stderr: "dexplan: no plan: invalid_start"
  stdout_contains: "status      invalid_start (the DMP planner explores GS_n: every finger must grasp at the start and the goal)"
- id: plan_goal_out_of_reach
  input: "a goal the fingers cannot reach"
  args: ["plan", "tests/data/bad/problems/goal_out_of_reach.yaml", "--quiet"]
  exit: 1
  stderr: "dexplan: no plan: invalid_goal"
  stdout_contains: "status      invalid_goal (invalid goal: ik: east cannot reach its contact (closest 184 mm))"
- id: plan_start_no_finger_can_let_go
  input: "a valid start grasp no finger can let go (no 3 of its 4 contacts are force closure)"
  args: ["plan", "tests/data/problems/box_no_finger_can_let_go.yaml", "--quiet"]
  exit: 1
  stderr: "dexplan: no plan: invalid_start"
  stdout_contains: "status      invalid_start (invalid start: no finger can let go: no 3 of the 4 contacts are force closure)"
- id: inspect_check_goal_in_palm
  input: "`inspect --check` of a goal sunk into the palm (every failure is listed on stdout)"
  args: ["inspect", "--check", "tests/data/problems/sphere_goal_in_palm.yaml"]
  exit: 1
  stderr: "dexplan: tests/data/problems/sphere_goal_in_palm.yaml: the start or goal fails its checks (0 start and 33 goal failures)"
  stdout_contains: "  FAIL  collision: object / palm"
- id: plan_time_limit_tiny
  input: "a time limit too short to plan (exit 1, not bad input)"
  args: ["plan", "configs/problems/pencil_inverting.yaml", "--time-limit", "0.001", "--quiet"]
  exit: 1
  stderr: "dexplan: no plan: timeout"
  stdout_contains: "status      timeout (the time limit ran out)"
- id: plan_invalid_json
  input: "truncated JSON"
  args: ["validate", "tests/data/bad/plans/invalid_json.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/invalid_json.json: invalid JSON: [json.exception.parse_error.101] parse error at line 21, column 0: syntax error while parsing object key - invalid string: control character U+000A (LF) must be escaped to \\u000A or \\n; last read: '\"path_length_before_smo<U+000A>'; expected string literal"
- id: plan_wrong_format
  input: "another format name"
  args: ["validate", "tests/data/bad/plans/wrong_format.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/wrong_format.json: format: expected 'dexplan-plan', got 'dexplan-plan-v2'"
- id: plan_missing_key
  input: "a step without waypoints"
  args: ["validate", "tests/data/bad/plans/missing_key.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/missing_key.json: steps[0].waypoints: missing key"
- id: plan_wrong_type
  input: "a string where a number goes"
  args: ["validate", "tests/data/bad/plans/wrong_type.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/wrong_type.json: steps[0].waypoints[0].X_WO.translation: expected 3 numbers"
- id: plan_number_overflow
  input: "a number beyond double range (1e999)"
  args: ["validate", "tests/data/bad/plans/number_overflow.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/number_overflow.json: invalid JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'"
- id: plan_joint_count
  input: "2 joints for a 3-joint finger"
  args: ["validate", "tests/data/bad/plans/joint_count.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/joint_count.json: steps[0].waypoints[1].q.north: expected 3 numbers"
- id: plan_unknown_finger
  input: "a finger the hand does not have"
  args: ["validate", "tests/data/bad/plans/unknown_finger.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/unknown_finger.json: steps[0].waypoints[1].q.thumb: unknown finger (the hand 'dexplan_four_finger' has: east, north, west, south)"
- id: plan_one_waypoint
  input: "a step with one waypoint"
  args: ["validate", "tests/data/bad/plans/one_waypoint.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/one_waypoint.json: steps[0].waypoints: expected at least 2 waypoints, got 1"
- id: plan_wrong_hand
  input: "a plan for another hand"
  args: ["validate", "tests/data/bad/plans/wrong_hand.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/wrong_hand.json: hand: expected 'dexplan_four_finger' (the problem's hand), got 'other_hand'"
- id: plan_unknown_step_type
  input: "an unknown step type"
  args: ["validate", "tests/data/bad/plans/unknown_step_type.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/unknown_step_type.json: steps[0].type: expected `transfer` or `regrasp`, got 'teleport'"
- id: plan_negative_seed
  input: "a negative seed"
  args: ["validate", "tests/data/bad/plans/negative_seed.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/negative_seed.json: seed: expected an integer >= 0"
- id: plan_partial_timings
  input: "one time_* key of seven"
  args: ["validate", "tests/data/bad/plans/partial_timings.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/partial_timings.json: statistics.time_graph: missing key"
- id: plan_regrasp_count
  input: "`regrasps` disagreeing with the steps"
  args: ["validate", "tests/data/bad/plans/regrasp_count.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/regrasp_count.json: regrasps: expected 0 (the number of regrasp steps), got 3"
- id: plan_missing_file
  input: "a plan file that does not exist"
  args: ["validate", "tests/data/bad/plans/no_such_plan.json", "--problem", "configs/problems/sphere_reorientation.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/plans/no_such_plan.json: cannot read the plan file"
- id: mesh_unsupported_format
  input: "a mesh in a format dexplan does not read (PLY)"
  args: ["inspect", "tests/data/bad/problems/mesh_ply.yaml"]
  exit: 2
  stderr: "dexplan: error: tests/data/bad/problems/mesh_ply.yaml:6: object.file: tests/data/bad/meshes/cube.ply: expected a mesh file named *.stl, *.obj or *.off (the formats dexplan reads), got '.ply'"

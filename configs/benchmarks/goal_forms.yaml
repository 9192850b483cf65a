# Goals as people state them (issue I): the seed's three tasks with their goal grasps left
# out (any valid grasp at the goal pose is a goal), beside the same tasks with the goal
# grasps, on the same seeds; and the sphere turned by pi about x to within 10 degrees and
# 5 mm in any grasp; and a can stood upright from lying on its side, any turn about its
# own axis (a free axis), any grasp. Usage:
#   dexplan bench configs/benchmarks/goal_forms.yaml --out goal_forms --jobs 2
name: goal_forms
runs: 50
base_seed: 1
time_limit: 60       # s per run
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  sphere: ../problems/sphere_reorientation.yaml
  sphere_any: ../problems/sphere_reorientation_any_grasp.yaml
  sphere_region: ../problems/sphere_reorientation_region.yaml
  box: ../problems/box_reorientation.yaml
  box_any: ../problems/box_reorientation_any_grasp.yaml
  pencil: ../problems/pencil_inverting.yaml
  pencil_any: ../problems/pencil_inverting_any_grasp.yaml
  can_upright: ../problems/can_upright.yaml
experiments:
  - problems: [sphere, sphere_any, sphere_region, box, box_any, pencil, pencil_any, can_upright]
    planners: dmp

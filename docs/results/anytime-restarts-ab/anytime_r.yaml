name: anytime_restarts
runs: 25
base_seed: 1
time_limit: 60
optimise_time: 10
memory_limit: 4096
problems:
  sphere: ../../../configs/problems/sphere_reorientation.yaml
  box: ../../../configs/problems/box_reorientation.yaml
  pencil: ../../../configs/problems/pencil_inverting.yaml
parameter_sets:
  restart1: {optimise_restart_rounds: 1}
  restart3: {optimise_restart_rounds: 3}
experiments:
  - problems: [sphere, pencil]
    planners: dmp
    parameters: [restart1, restart3]

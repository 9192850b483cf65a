name: inf4
runs: 50
base_seed: 1
time_limit: 60
memory_limit: 4096
problems:
  sphere: ../../../configs/problems/sphere_reorientation.yaml
  box: ../../../configs/problems/box_reorientation.yaml
  pencil: ../../../configs/problems/pencil_inverting.yaml
parameter_sets:
  inf09s01: {informed_fraction: 0.9, informed_slack: 0.1}
  inf095s02: {informed_fraction: 0.95, informed_slack: 0.2}
experiments:
  - problems: [sphere, box, pencil]
    planners: dmp
    parameters: [inf09s01, inf095s02]

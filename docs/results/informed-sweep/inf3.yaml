name: inf3
runs: 50
base_seed: 1
time_limit: 60
memory_limit: 4096
problems:
  sphere: ../../../configs/problems/sphere_reorientation.yaml
  box: ../../../configs/problems/box_reorientation.yaml
  pencil: ../../../configs/problems/pencil_inverting.yaml
parameter_sets:
  inf09s02: {informed_fraction: 0.9, informed_slack: 0.2}
  inf095s03: {informed_fraction: 0.95, informed_slack: 0.3}
  inf08s03: {informed_fraction: 0.8, informed_slack: 0.3}
experiments:
  - problems: [sphere, box, pencil]
    planners: dmp
    parameters: [inf09s02, inf095s03, inf08s03]

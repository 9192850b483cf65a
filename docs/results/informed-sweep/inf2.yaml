name: inf2
runs: 50
base_seed: 1
time_limit: 60
memory_limit: 4096
problems:
  sphere: ../../../configs/problems/sphere_reorientation.yaml
  box: ../../../configs/problems/box_reorientation.yaml
  pencil: ../../../configs/problems/pencil_inverting.yaml
parameter_sets:
  inf09: {informed_fraction: 0.9}
  inf09s03: {informed_fraction: 0.9, informed_slack: 0.3}
  inf10: {informed_fraction: 1.0}
experiments:
  - problems: [sphere, box]
    planners: dmp
    parameters: [inf09, inf09s03]
  - problems: [pencil]
    planners: dmp
    parameters: [default, inf09, inf09s03, inf10]

name: inf
runs: 50
base_seed: 1
time_limit: 60
memory_limit: 4096
problems:
  sphere: ../../../configs/problems/sphere_reorientation.yaml
  box: ../../../configs/problems/box_reorientation.yaml
  pencil: ../../../configs/problems/pencil_inverting.yaml
parameter_sets:
  inf08: {informed_fraction: 0.8}
  inf10: {informed_fraction: 1.0}
  inf10s03: {informed_fraction: 1.0, informed_slack: 0.3}
experiments:
  - problems: [sphere, box]
    planners: dmp
    parameters: [default, inf08, inf10, inf10s03]

name: bridge
runs: 30
base_seed: 1
time_limit: 60
memory_limit: 4096
problems:
  sphere: ../../../configs/problems/sphere_reorientation.yaml
  box: ../../../configs/problems/box_reorientation.yaml
  pencil: ../../../configs/problems/pencil_inverting.yaml
parameter_sets:
  nobridge: {bridge_attempts: 0}
  bridge200: {bridge_attempts: 200}
  bridge2000: {bridge_attempts: 2000}
experiments:
  - problems: [sphere, box]
    planners: dmp
    parameters: [nobridge, bridge200, bridge2000]
  - problems: [pencil]
    planners: dmp
    parameters: [nobridge, bridge200, bridge2000]

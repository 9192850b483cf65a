name: allegro_inf
runs: 20
base_seed: 1
time_limit: 60
memory_limit: 4096
problems:
  ball_horizontal: ../../../configs/problems/allegro_ball_horizontal.yaml
  ball_vertical: ../../../configs/problems/allegro_ball_vertical.yaml
  cube_horizontal: ../../../configs/problems/allegro_cube_horizontal.yaml
  can_roll: ../../../configs/problems/allegro_can_roll.yaml
parameter_sets:
  inf09s02: {informed_fraction: 0.9, informed_slack: 0.2}
experiments:
  - problems: [ball_horizontal, ball_vertical, cube_horizontal, can_roll]
    planners: dmp
    parameters: [default, inf09s02]

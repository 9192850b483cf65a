# The anytime improvement on the seed tasks (issue J): every run plans its first plan, then
# goes on for 10 s (optimise_time) and returns the cheapest plan found. The report plots
# the best cost against time per task (plots/TASK_cost.svg) and gives the first and the
# final cost. Usage:
#   dexplan bench configs/benchmarks/anytime.yaml --out anytime --jobs 2
# (`--runs 200` for the issue's table). Each round is a restart by default
# (optimise_restart_rounds: 1). Figures: docs/BENCHMARKS.md.
name: anytime
runs: 50
base_seed: 1
time_limit: 60       # s per run
optimise_time: 10    # s of improvement after the first plan
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  sphere: ../problems/sphere_reorientation.yaml
  box: ../problems/box_reorientation.yaml
  pencil: ../problems/pencil_inverting.yaml
experiments:
  - problems: [sphere, box, pencil]
    planners: dmp

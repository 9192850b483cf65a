# The GS_n sample projection by Ipopt (the default) and by Newton steps on its KKT system
# (projection.method: newton, Ipopt when they fail; issue K) on the seed tasks, the same
# seeds for both. Usage:
#   dexplan bench configs/benchmarks/projection_methods.yaml --out projection --jobs 1
# (about 10 min with one job, the issue's "one core"; docs/BENCHMARKS.md).
name: projection_methods
runs: 50
base_seed: 1
time_limit: 60       # s per run
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  sphere: ../problems/sphere_reorientation.yaml
  box: ../problems/box_reorientation.yaml
  pencil: ../problems/pencil_inverting.yaml
parameter_sets:
  newton: {projection: {method: newton}}
experiments:
  - problems: [sphere, box, pencil]
    planners: dmp
    parameters: [default, newton]

# A quick look at every seed task through the same command as the seed tables (CTest
# bench_smoke): two runs per experiment with a 3 s limit, so the batch ends in well under a
# minute; runs that do not finish in time are recorded as timeouts.
#
#   dexplan bench configs/benchmarks/smoke.yaml --out OUT --jobs 2
name: smoke
runs: 2
base_seed: 1
time_limit: 3        # s per run
kill_grace: 10       # s more before a run that does not return is killed
memory_limit: 4096   # MiB per run
problems:
  sphere: ../problems/sphere_reorientation.yaml
  box: ../problems/box_reorientation.yaml
  pencil: ../problems/pencil_inverting.yaml
experiments:
  - problems: [sphere, box]
    planners: [dmp, classic]
  - problems: pencil
    planners: dmp

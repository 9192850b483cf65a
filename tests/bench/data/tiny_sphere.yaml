# A tiny benchmark for the sharding test (tests/bench/bench_shard_merge_test.sh): the sphere with
# the DMP planner, 4 runs, and a limit far above what those runs need, so that every column
# but the times is the same in every batch.
name: tiny_sphere
runs: 4
base_seed: 7
time_limit: 60
memory_limit: 4096
problems:
  sphere: ../../../configs/problems/sphere_reorientation.yaml
experiments:
  - problems: sphere
    planners: dmp

# One thread against two (DmpPlannerOptions::threads; issue K) on the pencil, the same seeds:
# the plans are the same with both, so the ratio of the times is run by run. Usage, on an
# idle machine (the two threads need both cores; one run at a time):
#   dexplan bench configs/benchmarks/threads.yaml --out threads --jobs 1
# (about 9 min; docs/BENCHMARKS.md, "Threads").
name: threads
runs: 200
base_seed: 1
time_limit: 60       # s per run
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  pencil: ../problems/pencil_inverting.yaml
parameter_sets:
  one_thread: {threads: 1}
  two_threads: {threads: 2}
experiments:
  - problems: [pencil]
    planners: dmp
    parameters: [one_thread, two_threads]

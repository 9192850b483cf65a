# The seed paper's Tables I-III (Saut et al., IROS 2007, Section IV): 200 runs of the
# proposed method ("dmp") and of the classic PRM baseline ("classic") on the sphere and box
# reorientations (Tables I and II), and of the proposed method on the pencil inverting
# (Table III; the paper did not run the classic method there: "up to several hours").
# Every run has 60 s of wall-clock time (the D2 acceptance limit; the paper had none) and
# 4 GiB of address space; a run over its limit is a failure (status timeout).
#
#   dexplan bench configs/benchmarks/seed_tables.yaml --out OUT --jobs 1
#
# Run i of every experiment is seeded with DeriveSeed(base_seed, i), so dmp and classic see
# the same seeds. Experiment names: sphere.dmp, sphere.classic, box.dmp, box.classic,
# pencil.dmp.
name: seed_tables
runs: 200
base_seed: 1
time_limit: 60       # s per run
memory_limit: 4096   # MiB per run (RLIMIT_AS)
problems:
  sphere: ../problems/sphere_reorientation.yaml
  box: ../problems/box_reorientation.yaml
  pencil: ../problems/pencil_inverting.yaml
experiments:
  - problems: [sphere, box]
    planners: [dmp, classic]
  - problems: pencil
    planners: dmp

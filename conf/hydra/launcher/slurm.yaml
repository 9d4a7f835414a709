# SLURM cluster multirun via submitit: `hydra/launcher=slurm`, e.g.
#   python -m replication.simulate -m +study=montecarlo hydra/launcher=slurm \
#       hydra.launcher.partition=<your partition> hydra.launcher.account=<your account>
# One array task per job; results land in the same fixed folders as a local run.
defaults:
  - submitit_slurm

submitit_folder: ${hydra.sweep.dir}/.submitit/%j
timeout_min: 30
cpus_per_task: 1
tasks_per_node: 1
mem_gb: 2
nodes: 1
name: ${hydra.job.name}
partition: null
account: null
array_parallelism: 256
setup:
  - export REPLICATION_CACHE_DIR=${oc.env:PWD}/.numba_cache OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1

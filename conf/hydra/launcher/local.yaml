# Local parallel multirun on this machine: `hydra/launcher=local` (what `make ablations` uses).
# One job per core; each worker process is reused across jobs (loky), so the compiled loop is loaded
# once per worker. The numerical code is single-threaded; the Makefile pins BLAS/OpenMP to one thread.
defaults:
  - joblib

n_jobs: 2
backend: loky
verbose: 5        # joblib's progress display: "Done N out of M | elapsed"
batch_size: auto

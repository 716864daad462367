# Hydra's joblib launcher (one job per core, n_jobs: -1) with shipmc's additions
# (shipmc/running/launching.py): a job that fails or a worker that is killed costs only its own job; the
# sweep runs the others, aggregates them, lists the lost ones in missing.csv and exits with code 3.
# hydra/launcher=joblib is Hydra's own, which gives up the whole sweep at the first failed job.
defaults:
  - joblib

_target_: hydra_plugins.shipmc_local.launcher.LocalLauncher

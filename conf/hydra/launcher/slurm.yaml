# Slurm through Hydra's submitit launcher (pip install -e ".[slurm]"), with shipmc's additions
# (shipmc/running/slurm.py: a resource check before submitting, progress lines, tasks that end without
# results reported in missing.csv). README, Running on a cluster:
#   python -m shipmc +sweep=grid hydra/launcher=slurm hydra.launcher.partition=<yours>
# One sweep job per array task; mc.workers processes share its replicates (give it as many CPUs:
# hydra.launcher.cpus_per_task=4 mc.workers=4).
defaults:
  - submitit_slurm

_target_: hydra_plugins.shipmc_slurm.launcher.SlurmLauncher
timeout_min: 120
cpus_per_task: 1
mem_gb: 2
tasks_per_node: 1
nodes: 1
array_parallelism: 64
submitit_folder: ${hydra.sweep.dir}/.submitit/%j

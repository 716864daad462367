# Slurm through Hydra's submitit launcher (pip install -e ".[slurm]"), with settings for shipmc:
#   python -m shipmc +sweep=grid hydra/launcher=slurm hydra.launcher.partition=<yours> mc.workers=4
# One sweep job per Slurm task; inside it mc.workers processes share the replicates.
defaults:
  - submitit_slurm

timeout_min: 120
cpus_per_task: 4
mem_gb: 8
tasks_per_node: 1
nodes: 1
array_parallelism: 64
submitit_folder: ${hydra.sweep.dir}/.submitit/%j

# @package _global_
# The paper's Table 1 wave heights, Hs = 1..6 m.
# python -m shipmc +sweep=waves runs it as a multirun (no -m); other overrides apply to every job.
sweep_name: waves
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      waves.Hs: 1,2,3,4,5,6

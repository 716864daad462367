# @package _global_
# Controller variants on common random numbers.
# python -m shipmc +sweep=controllers runs it as a multirun (no -m); other overrides apply to every job.
sweep_name: controllers
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      controller: eso_bftsm,eso_bftsm_robust,eso_bntsm,backstepping,backstepping_noeso,pid

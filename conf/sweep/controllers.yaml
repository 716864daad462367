# @package _global_
# The controllers on common random numbers, each with the gains of the tuning in force: on the
# default sea (tuning=physical) every one tuned alike by pipelines.tune (docs/compare.md); with
# scenario=paper the paper's gains. The hand-tuned controller=eso_bftsm_robust is left out: its
# tuning effort is not the others'.
# python -m shipmc +sweep=controllers runs it as a multirun (no -m); other overrides apply to every job.
sweep_name: controllers
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      controller: eso_bftsm,eso_bntsm,backstepping,backstepping_noeso,pid

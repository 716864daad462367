# @package _global_
# The paper's comparison (Figs 10-11) over its Table 1 wave heights.
# python -m shipmc +sweep=paper runs it as a multirun (no -m); other overrides apply to every job.
sweep_name: paper
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      controller: eso_bftsm,eso_bntsm,backstepping
      waves.Hs: 1,2,3,4,5,6

# @package _global_
# Waves x speeds x tracks x controllers: 6 x 5 x 6 x 6 = 1080 jobs; reduce mc.runs.
# python -m shipmc +sweep=grid runs it as a multirun (no -m); other overrides apply to every job.
sweep_name: grid
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      waves.Hs: 1,2,3,4,5,6
      ship.speed: 5.0,6.0,7.2,8.0,9.0
      track: sinusoid,multisine,straight,circle,figure_eight,route
      controller: eso_bftsm,eso_bftsm_robust,eso_bntsm,backstepping,backstepping_noeso,pid

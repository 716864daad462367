# @package _global_
# Track shapes.
# python -m shipmc +sweep=tracks runs it as a multirun (no -m); other overrides apply to every job.
sweep_name: tracks
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      track: sinusoid,multisine,straight,circle,figure_eight,route

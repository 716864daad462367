# @package _global_
# Ship speeds [m/s] around YULONG's 7.2 m/s service speed (Nomoto-scaled K, T).
# python -m shipmc +sweep=speeds runs it as a multirun (no -m); other overrides apply to every job.
sweep_name: speeds
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      ship.speed: 5.0,6.0,7.2,8.0,9.0

# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.53 m, rudder travel 337.9 deg, 0/128 diverged. Trial 1; commit d6d3328, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
c1: 0.06074641000256599
tau: 1.029430259063383
w0: 0.20748726135587692
c2: 0.0078061652765963946
k1: 0.003260198443287394

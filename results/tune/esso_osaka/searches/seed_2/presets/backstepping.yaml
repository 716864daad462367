# ESO-backstepping tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges Backstepping.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 10.6 m, rudder travel 270.9 deg, 0/128 diverged. Trial 64; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
c1: 0.00689380352427541
tau: 18.519919137949188
w0: 0.021870053531693374
c2: 0.00047675582950450733
k1: 9.461468504110368e-11

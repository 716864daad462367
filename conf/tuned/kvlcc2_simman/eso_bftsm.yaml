# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 6.23 m, rudder travel 118.2 deg, 0/128 diverged. Trial 3; commit 4b7c81e, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
anti_windup: true
c1: 0.054292056109690574
tau: 42.31892361871987
w0: 0.049243790175268524
beta: 2687.381190085626
mu: 3.993592068652478e-08
eta: 0.0002654270585671304

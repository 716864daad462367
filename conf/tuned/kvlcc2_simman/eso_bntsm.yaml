# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 3.67 m, rudder travel 232.5 deg, 0/128 diverged. Trial 120; commit 4b7c81e, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
anti_windup: true
c1: 0.001638233569807174
tau: 7.731699330226293
w0: 0.030691081911409856
beta: 0.0025866485188978166
k: 4.2972562105698284e-07
phi: 0.013836851075462772

# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.73 m, rudder travel 309.6 deg, 0/128 diverged. Trial 90; commit a3d4f72+changes, 2026-12-17.
anti_windup: true
c1: 0.07025290195409256
tau: 8.707506928643388
w0: 0.9333757312232802
beta: 181.93680615009833
mu: 0.004747968094930606
eta: 5.510726741428085e-07

# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.46 m, rudder travel 382.9 deg, 0/128 diverged. Trial 124; commit 2ed78eb, 2026-12-24.
anti_windup: true
c1: 0.036841619536311765
tau: 1.5674199912982558
w0: 0.1624199249595664
beta: 0.022455046918803716
k: 1.4263922737675643e-07
phi: 0.0021288067061334295

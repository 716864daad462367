# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.48 m, rudder travel 384.5 deg, 0/128 diverged. Trial 63; commit 2ed78eb, 2026-12-24.
anti_windup: true
c1: 0.02689496061543926
tau: 0.6711753568788648
w0: 0.2254938105374528
beta: 0.01824671901606967
k: 3.002561437392145e-05
phi: 0.025039872822654595

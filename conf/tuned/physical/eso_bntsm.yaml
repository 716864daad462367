# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.87 m, rudder travel 325.6 deg, 0/128 diverged. Trial 55; commit d6d3328, 2026-12-24.
anti_windup: true
c1: 0.08024153633820633
tau: 15.175465311090518
w0: 0.197857997150915
beta: 0.1119730355939099
k: 3.216485852095603e-06
phi: 0.00012181575965770814

# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 10.7 m, rudder travel 292.5 deg, 0/128 diverged. Trial 113; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
anti_windup: true
c1: 0.0013723349091215463
tau: 17.476178290547594
w0: 0.030104378314747132
beta: 6.000304285602251e-05
k: 2.07416223760032e-07
phi: 0.00015075030115378437

# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.17 m, rudder travel 380.7 deg, 0/128 diverged. Trial 78; commit 742fcea, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
anti_windup: true
c1: 0.06722934256151518
tau: 0.9090163239321446
w0: 0.12420613619185919
beta: 103.85002892250189
mu: 9.90389719686218e-07
eta: 3.529236756434134e-05

# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 4.85 m, rudder travel 372.3 deg, 0/128 diverged. Trial 91; commit 2231687, 2026-12-24.
anti_windup: true
c1: 0.06722934256151518
tau: 11.760200517863376
w0: 0.07103920593323278
beta: 925.2580884833625
mu: 0.004747968094930606
eta: 0.003282692703758185

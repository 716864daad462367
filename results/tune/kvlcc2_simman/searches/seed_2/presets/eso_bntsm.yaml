# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 3.48 m, rudder travel 357.5 deg, 0/128 diverged. Trial 67; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
anti_windup: true
c1: 0.0014636675918016143
tau: 5.1486809461167065
w0: 0.0426060630801483
beta: 0.0023021870809650474
k: 1.2965897642200288e-07
phi: 0.010012128717546767

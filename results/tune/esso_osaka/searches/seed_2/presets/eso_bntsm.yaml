# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 2; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 12 m, rudder travel 305.6 deg, 0/128 diverged. Trial 95; commit 62bc06f, 2026-12-25.
# Extra overrides: experiment=esso_osaka
anti_windup: true
c1: 0.02070247857986436
tau: 25.981120965107138
w0: 0.06056645871502341
beta: 0.00025218645669725125
k: 8.249640401485079e-08
phi: 0.005269236509986835

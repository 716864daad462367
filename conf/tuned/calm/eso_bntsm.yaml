# ESO-BNTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges EsoBntsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 20 deg and at most 30 reversals per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 1.96 m, rudder travel 19.7 deg, 0/128 diverged. Trial 73; commit d9e82bc, 2026-12-25.
# Extra overrides: waves=calm
anti_windup: true
c1: 0.02572201814838384
tau: 12.99810333721164
w0: 0.0704151009976781
beta: 0.007523759693484753
k: 2.1614547337295512e-05
phi: 0.012667470586482798

# ESO-BFTSM tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 1; search ranges EsoBftsm.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 5.18 m, rudder travel 379.5 deg, 0/128 diverged. Trial 110; commit 53cc5ca, 2026-12-25.
# Extra overrides: experiment=kvlcc2_simman
anti_windup: true
c1: 0.0033509260258822284
tau: 6.0982134095119624
w0: 0.032434078036255844
beta: 196.89831581057558
mu: 1.413452090448492e-05
eta: 2.109760029356081e-05

# PID tuned on the default sea by `python -m pipelines.tune` (generated: do not edit).
# Objective: mean cross-track RMS and rudder travel, 16 replicates of mc.seed=1000;
# any divergence infeasible; NSGA-II, 16 x 8 trials, seed 0; search ranges PID.SEARCH.
# Chosen: least held-out cross-track RMS with rudder travel <= 400 deg per run on 128 replicates of mc.seed=2000
# Held out: cross-track RMS 7.35 m, rudder travel 386.3 deg, 0/128 diverged. Trial 120; commit d6d3328, 2026-12-24.
# The ESO's bandwidth searched only up to a third of the peak encounter frequency
wn: 0.1849527694637808
zeta: 1.9735490299969474

# KVLCC2 on a plant checked against measurements: conf/ship/kvlcc2.yaml with its six MMG yaw
# coefficients fitted to the SIMMAN 2008 free-running tests (MARIN; HSVA) in place of Yasukawa and
# Yoshimura's (shipmc/manoeuvring/indexfit.py; python -m pipelines.simman --fit,
# results/manoeuvres/simman_fit_coefficients.csv, row "none (all)"; predicted leave-one-manoeuvre-out,
# 7 of MARIN's 8 first and second 10/10 and 20/20 overshoots fall within 2 deg, against 2 of 8 with the
# published set: docs/model.md, Measured trials). Design model: Nomoto K, T fitted to this plant's
# 10/10 zig-zag, the procedure of conf/ship/kvlcc2.yaml (manoeuvres.nomoto_from_zigzag; a test checks
# them): the fitted plant is less stable in yaw, so K and T are 47 % and 53 % above kvlcc2's.
defaults:
  - /ship/kvlcc2@_here_
  - _self_
name: kvlcc2_simman
K: 0.07087
T: 221.5
mmg_fit: {N_v: -0.162, N_r: -0.04662, N_vvv: -0.02504, N_vvr: -0.4536, N_vrr: 0.07388, N_rrr: -0.01358}
source: "Yasukawa and Yoshimura 2015 (MMG standard method), KVLCC2 full scale; yaw coefficients fitted to SIMMAN 2008"

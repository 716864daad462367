# Esso Osaka at full scale, on the MMG plant fitted to the model's free-running trials
# (conf/ship/esso_osaka.yaml: the authors' set, read from ../shared/data, with the seven hull
# coefficients fitted to the eight trials; leave-one-trial-out in results/trials/mmg_fit.csv).
# Froude similarity from the 3 m model, lambda = 325 / 3 = 108.33 (shipmc/plants/osaka.py, scale):
# Lpp 325 m (the ship's), B and d x lambda, U = 0.4 m/s x sqrt(lambda) = 4.163 m/s (8.1 kn, Fn 0.074,
# the trials' own); no Reynolds correction (documented there). Steering gear: a VLCC's, as KVLCC2's
# (SIMMAN's 2.32 deg/s, T_E = 1 s a choice), not the model's ideal servo. Design model: Nomoto K, T
# fitted to this plant's own 10/10 zig-zag (manoeuvres.nomoto_from_zigzag; a test checks them).
defaults:
  - /ship/esso_osaka@_here_
  - _self_
name: esso_osaka_full
L: 325.0
B: 53.00
d: 21.79
U: 4.1633
K: 0.01968
T: 223.1
T_E: 1.0
rate_max_deg_s: 2.32
model: mmg
source: "Miyauchi et al. 2022 (FRT-DS-ESSO), the 3 m model's MMG fitted to its trials, Froude-scaled to 325 m"

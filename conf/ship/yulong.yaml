# YULONG, Dalian Maritime University training ship (paper §IV; Nomoto K, T at 7.2 m/s).
# Servo (not given by the paper): K_E = 1, T_E = 2.5 s, 35 deg, 3 deg/s (docs/model.md, Plant).
defaults:
  - /schema/ship/ship_schema@_here_
  - _self_
name: yulong
L: 126.0
B: 20.8
d: 8.0
Cb: 0.681
U: 7.2
K: 0.478
T: 216.0
# Norrbin cubic: the paper prints alpha' = 30, primed (non-dimensional, as its K', T' would be):
# n3' = n3 (U/L)^2 = 30 with n3 = alpha K, so alpha = 30 (L/U)^2 / K = 19220.7 s^3 (docs/model.md,
# Ships): a steady 35 deg turn of 3.74 L at 1.75 deg/s (30 s^3 gave 0.60 L at 11 deg/s).
# scenario=paper runs ship=yulong_paper, with the 30 s^3 the paper's simulation used.
alpha: 19220.7
# truth plant: the design model itself; ship.model=clarke: the linear 3-DOF model of L, B, d, Cb
# (docs/model.md, Truth plants; results/manoeuvres/ compares the two)
model: norrbin
source: "Ning et al. 2021, IEEE Access 9, §IV"

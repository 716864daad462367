# Mariner class cargo ship: first-order autopilot design point of Fossen's MSS (SIMmariner.m):
# K = 0.185 1/s, T = 107.3 s at U = 7.7175 m/s, L = 160.93 m, rudder 40 deg, 5 deg/s.
# No Norrbin cubic term is published with it (alpha = 0). B, d, Cb: the Mariner hull
# (Chislett and Strom-Tejsen 1965), used only by the physical wave models.
defaults:
  - /schema/ship/ship_schema@_here_
  - _self_
name: mariner
L: 160.93
B: 23.17
d: 8.23
Cb: 0.6
U: 7.7175
K: 0.185
T: 107.3
alpha: 0.0
T_E: 1.0
delta_max_deg: 40.0
rate_max_deg_s: 5.0
# truth plant: the design model itself; ship.model=clarke: the linear 3-DOF model of L, B, d, Cb
# (docs/model.md, Truth plants; results/manoeuvres/ compares the two)
model: norrbin
source: "Fossen, MSS SIMmariner.m"

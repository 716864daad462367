# Backstepping/DSC without the ESO: h_hat is the nominal model term -a1 r - a2 r^3.
defaults:
  - /schema/controller/backstepping_schema@_here_
  - _self_
c1: 0.05
c2: 0.2
k1: 0.01   # weight of e1; the textbook 1 gives poles >= 1 rad/s the servo cannot follow
tau: 3.0
use_eso: false

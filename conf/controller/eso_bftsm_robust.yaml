# ESO-BFTSM retuned for a real steering gear (docs/model.md, The paper's gains and their limits):
# a slow heading loop the rudder can follow (c1 = 0.02 1/s), a gentle reaching law, E frozen while
# the rudder saturates, a low ESO bandwidth (less rudder wear). Converges from 20 deg / 100 m with
# T_E = 2.5 s and 3 deg/s.
defaults:
  - /schema/controller/eso_bftsm_schema@_here_
  - _self_
c1: 0.02
mu: 1.0e-5
eta: 1.0e-5
anti_windup: true
w0: 1.0

# ESO-BNTSM, the paper's comparison (Figs 10-11): nonsingular terminal sliding surface
# s = E + (1/beta) sig(e2)^(p/q) (Feng, Yu, Man, Automatica 38, 2002) on the same DSC step and
# ESO, paper-like gains (its own gains are not given); switching term smoothed in a boundary layer.
defaults:
  - /schema/controller/eso_bntsm_schema@_here_
  - _self_
c1: 1.0
tau: 3.0
beta: 0.008          # 1/125, the BFTSM's beta
p_over_q: 1.2857142857142858   # 9/7, the BFTSM's lambda
k: 1.0e-3            # rad/s^2
phi: 1.0e-3          # rad
w0: 100.0

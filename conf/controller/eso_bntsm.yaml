# ESO-BNTSM, the paper's comparison (Figs 10-11): nonsingular terminal sliding surface
# s = E + (1/beta) sig(e2)^(p/q) (Feng, Yu, Man, Automatica 38, 2002) on the same DSC step and
# ESO. The paper gives no gains; the constructor's defaults take the BFTSM's beta (1/125) and
# exponent (9/7) and smooth the switching term in a 1e-3 rad boundary layer.
defaults:
  - /schema/controller/eso_bntsm_schema@_here_
  - _self_
  - optional /tuned@_here_: ${tuning}/eso_bntsm   # the tuning's gains (conf/tuning)

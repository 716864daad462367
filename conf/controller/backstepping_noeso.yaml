# Backstepping/DSC without the ESO: h_hat is the nominal model term -a1 r - a2 r^3.
defaults:
  - /schema/controller/backstepping_schema@_here_
  - _self_
  - optional /tuned@_here_: ${tuning}/backstepping_noeso   # the tuning's gains (conf/tuning)
use_eso: false

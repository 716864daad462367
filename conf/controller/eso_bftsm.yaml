# ESO-BFTSM with the paper's gains (§IV), which are the constructor's defaults
# (shipmc/control/controllers.py; corrected law).
defaults:
  - /schema/controller/eso_bftsm_schema@_here_
  - _self_
  - optional /tuned@_here_: ${tuning}/eso_bftsm   # the tuning's gains (conf/tuning)

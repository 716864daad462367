# The paper's sinusoid scaled to KVLCC2 (conf/experiment/kvlcc2_simman.yaml): 300 m and 5000 m
# x 320 / 126, i.e. 2.38 and 39.7 ship lengths as on YULONG.
defaults:
  - /track/sinusoid@_here_
  - _self_
amplitude: 761.90
wavelength: 12698.4

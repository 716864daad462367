# The paper's sinusoid scaled to Esso Osaka (conf/experiment/esso_osaka.yaml): 300 m and 5000 m
# x 325 / 126, i.e. 2.38 and 39.7 ship lengths as on YULONG.
defaults:
  - /track/sinusoid@_here_
  - _self_
amplitude: 773.81
wavelength: 12896.8

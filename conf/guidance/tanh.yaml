# The paper's eq. 8 desired-heading law.
defaults:
  - /schema/guidance/tanh_schema@_here_
  - _self_
l0: 0.003
l1: 3.0
l2: 0.008

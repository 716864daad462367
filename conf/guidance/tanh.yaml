# The paper's eq. 8 desired-heading law (defaults: the paper's l0 = 0.003, l1 = 3, l2 = 0.008).
defaults:
  - /schema/guidance/tanh_schema@_here_
  - _self_

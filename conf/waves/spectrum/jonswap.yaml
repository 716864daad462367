# JONSWAP, peak period Tp [s] (null: the PM peak of Hs), peak enhancement gamma.
defaults:
  - /schema/waves/spectrum/jonswap_schema@_here_
  - _self_
Tp: null
gamma: 3.3

# JONSWAP, peak period Tp [s] (null: the PM peak of Hs), peak enhancement gamma.
defaults:
  - jonswap_schema
  - _self_
Tp: null
gamma: 3.3

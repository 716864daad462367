# JONSWAP, peak period Tp [s] (null: the PM peak of Hs), peak enhancement gamma (default 3.3).
defaults:
  - /schema/waves/spectrum/jonswap_schema@_here_
  - _self_

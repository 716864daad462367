# JONSWAP, peak period Tp [s] (null: the PM peak of Hs), peak enhancement gamma (null: DNV's rule
# from Tp / sqrt(Hs); 1 at the PM peak, so set Tp or gamma for a peaked sea).
defaults:
  - /schema/waves/spectrum/jonswap_schema@_here_
  - _self_

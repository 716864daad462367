"""Manoeuvres and measured trials: turning circle, zig-zag and spiral on any truth plant with the
Nomoto fit (``manoeuvres``), the trial file format and reader (``trials``), the open-loop replay
of a record (``openloop``), MMG coefficients fitted to trials' time series (``mmgfit``) and to
published manoeuvre indices (``indexfit``); no Hydra.
"""

# Wave filter between the sensors and the autopilot: kalman (shipmc/control/wavefilter.py), Fossen's
# band-pass wave model gain-scheduled with the heading (model=lowpass: the first pass's filter).
defaults:
  - /schema/wave_filter/wave_filter_schema@_here_
  - _self_
kind: kalman   # the band-pass model (the schema's wave_filter.model)

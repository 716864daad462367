# Save replicate 0 of each job as replicate_000.rrd beside its metrics.csv (open: rerun FILE).
defaults:
  - /schema/record/record_schema@_here_
  - _self_

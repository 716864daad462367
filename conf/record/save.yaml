# Save replicate 0 of each job as replicate_000.rrd beside its metrics.csv (open: rerun FILE).
defaults:
  - record_schema
  - _self_
sink: save

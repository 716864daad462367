# Stream replicate 0 to a running viewer (rerun --serve, or the desktop app) at record.url.
defaults:
  - record_schema
  - _self_
sink: connect

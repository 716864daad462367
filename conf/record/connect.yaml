# Stream replicate 0 to a running viewer (rerun --serve, or the desktop app) at record.url.
defaults:
  - /schema/record/record_schema@_here_
  - _self_
sink: connect

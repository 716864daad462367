# YULONG as the paper's simulation had it (scenario=paper): its printed alpha' = 30 read as
# 30 s^3, the reading docs/paper.md reproduces; everything else is conf/ship/yulong.yaml, which reads
# it as the non-dimensional n3' = 30 (alpha = 19220.7 s^3, docs/model.md, Plant).
defaults:
  - /ship/yulong@_here_
  - _self_
alpha: 30.0

# @package _global_
# Gains tuned on the default sea (conf/tuned/physical/<controller>.yaml, written by
# `python -m pipelines.tune`): every controller with the same budget and rule (docs/compare.md).
# A controller without a tuned preset (eso_bftsm_robust) keeps its own gains.

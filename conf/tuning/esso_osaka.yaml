# @package _global_
# Gains tuned alike on Esso Osaka's trial-checked plant (needs the measured data), the default problem scaled to the ship
# (conf/tuned/esso_osaka/<controller>.yaml, written by `python -m pipelines.tune --out
# results/tune/esso_osaka --presets conf/tuned/esso_osaka experiment=esso_osaka`: the same
# trials, replicates, budget and rule as tuning=physical). experiment=esso_osaka selects it.

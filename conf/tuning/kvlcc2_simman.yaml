# @package _global_
# Gains tuned alike on KVLCC2's SIMMAN-checked plant, the default problem scaled to the ship
# (conf/tuned/kvlcc2_simman/<controller>.yaml, written by `python -m pipelines.tune --out
# results/tune/kvlcc2_simman --presets conf/tuned/kvlcc2_simman experiment=kvlcc2_simman`: the same
# trials, replicates, budget and rule as tuning=physical). experiment=kvlcc2_simman selects it.

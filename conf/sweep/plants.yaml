# @package _global_
# The controllers on the design model and on Clarke's linear sway-yaw truth (docs/model.md, Truth
# plants), common random numbers. For KVLCC2 on the MMG truth:
#   python -m shipmc +sweep=plants ship=kvlcc2 ship.model=norrbin,mmg
sweep_name: plants
hydra:
  mode: MULTIRUN
  sweeper:
    params:
      controller: eso_bftsm_robust,eso_bftsm,eso_bntsm,backstepping,pid
      ship.model: norrbin,clarke

"""The doors in: the Hydra job (``app``), the command line (``cli``), the Python API (``api``, re-
exported by ``shipmc``), the callbacks every run registers (``callbacks``) and the launchers
(``launching`` local, ``slurm`` for a cluster).
"""

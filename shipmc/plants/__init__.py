"""The truth plants: the ship's nominal data and the Norrbin yaw plant with its steering gear and
planar kinematics (``vessel``), Clarke's linear sway-yaw plant (``clarke``), the MMG 3-DOF plant
(``mmg``) and Osaka University's MMG coefficient files (``osaka``).  Pure classes and functions
over a leading batch axis; no Hydra.
"""

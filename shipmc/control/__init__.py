"""The autopilot's parts: the track (``tracks``), the desired-heading guidance (``guidance``), the
control laws (``controllers``) and their extended state observer (``observer``), the sensors
(``sensors``), the wave filter (``wavefilter``) and the position filter (``navigation``).  The
chain that samples them is ``simulation.autopilot``; no Hydra.
"""

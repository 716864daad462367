"""The environment acting on the hull: wave spectra and their realisation (``waves``), the sea as a
plug-in acting through the hull's response and mean drift (``sea``, with the MSS hull data of
``hydro``), the calibrated yaw forcing (``forcing``), wind and current (``wind``) and Blendermann's
wind loads (``windload``).  Each returns ``base.contracts.Loads`` for the plant; no Hydra.
"""

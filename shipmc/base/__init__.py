"""The base layer: batch arithmetic (``batchmath``), the input error (``errors``), declared ranges
with units (``ranges``), the plug-in contracts every model meets (``contracts``: ``Signals``,
``Loads`` and one ``Protocol`` per kind) and the display names (``labels``).  It imports nothing
else of shipmc, and nothing of Hydra.
"""

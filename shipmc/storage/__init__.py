"""The job folder, owned in one place: every file name and atomic writing (``files``), the
manifest that makes a job finished, its lock and resume (``manifest``), and the listing of past
runs and sweeps (``catalog``).
"""

"""What a job or a sweep hands a reader: sweep statistics (``aggregation``), the paper tables
(``tables``), the job's outputs while it runs (``outputs``), Rerun recordings (``recording``,
``comparison``, drawn with ``drawing``) and the quick-look figure (``quicklook``).
"""

"""Outputs: what users read, from a ``Model`` and its ``Run``.

Takes a ``Model`` (and a ``Run`` of it); gives Autolev's output table (``table``) and other
formats (``formats``), plots (``plot``), the transcript ``.all`` (``transcript``, printed
after ``tidy``) and standalone programs (``emit``: printers over ``backends.lower``).  It
never imports the parser or the evaluator.
"""

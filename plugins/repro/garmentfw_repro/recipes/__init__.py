"""The ``repro`` group, one option per row of the paper's tables, and the ``repro_sweep`` recipe."""

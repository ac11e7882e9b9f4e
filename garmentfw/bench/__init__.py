"""The core's benchmarks (``garmentfw bench <name>``), registered through the benchmarks hook.

Each module measures one part of the core against a peer run in the same process and prints
the ratio. Nothing in the core imports this package; plugins keep theirs beside their own code
(one ``bench`` module per plugin, registered the same way).
"""

"""The cloth solver (XPBD on the CPU with compiled kernels)."""

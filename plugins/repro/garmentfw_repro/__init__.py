"""The APS-Net paper's reproduction for garmentfw: its report catalogue and the ``repro`` recipes.

Installed, ``garmentfw report`` shows the paper's Tables 1-4 and folding beside the paper's
numbers (:data:`garmentfw_repro.catalogue.APSNET`), and ``--recipe repro_sweep`` runs every row.
"""

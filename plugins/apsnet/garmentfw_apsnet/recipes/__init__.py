"""APS-Net's recipe groups (``policy/``, ``train/``, ``weights/``), served through ``garmentfw_recipe_search_paths``."""

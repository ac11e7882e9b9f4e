"""Cloth Funnels's recipe groups (``policy/``, ``train/``), served through ``garmentfw_recipe_search_paths``."""

"""The core's own components.

Every module here is a plugin registered before the external ones, through the same hooks
(see :mod:`garmentfw.hooks.hookspecs`).
"""

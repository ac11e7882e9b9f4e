"""An example third-party garmentfw plugin."""

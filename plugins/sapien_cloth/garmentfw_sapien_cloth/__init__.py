"""garmentfw plugin: the SAPIEN cloth simulator (dual UR5, XPBD cloth, primitives)."""

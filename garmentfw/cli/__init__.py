"""Command-line entry points: one module per subcommand, each exposing ``register(subparsers)``."""

"""Sub-commands of ``exocosim``; each module has ``register(subparsers)``."""

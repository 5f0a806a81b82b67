"""One module per sub-command of ``macrogen``; each offers ``register(subparsers)``."""

"""Sub-commands of ``upfc-ros``: each module has ``register(subparsers)`` and ``run(args)``."""

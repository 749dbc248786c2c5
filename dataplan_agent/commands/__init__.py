"""CLI commands; each module registers its subcommands with ``register(subparsers)``.

Modules import their heavy dependencies inside the command functions so ``dataplan --help`` is fast.
"""

COMMAND_MODULES = ("planning", "episodes", "anticipation", "bench", "rl")

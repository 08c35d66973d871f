"""Exit codes of the `hitecc` command."""

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT, EXIT_SOLVER, EXIT_MONITOR = 0, 1, 2, 3, 4

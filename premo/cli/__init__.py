"""premo's command-line interface (argparse)."""

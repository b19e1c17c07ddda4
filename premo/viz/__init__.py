"""Matplotlib figures (Agg backend); imported lazily by the CLI, never by the maths modules."""

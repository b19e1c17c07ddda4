"""Precision analysis: guaranteed bounds, Monte Carlo verification, sensitivity."""

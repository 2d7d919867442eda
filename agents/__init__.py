"""Hierarchical agents, options and baselines (issue 6)."""

"""Sweep configurations of the paper's experiments, shipped with hilp (``hilp sweep --list``; docs/experiments.md)."""

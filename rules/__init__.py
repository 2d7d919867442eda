"""Shipped rule files: one folder per domain with ``signature.lp``, ``reference.lp`` and examples.

Found at run time through :mod:`importlib.resources` (see :func:`hilp.logic.resources.rule_path`).
"""

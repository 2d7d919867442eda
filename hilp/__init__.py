"""hilp: interpretable model-based hierarchical RL with rules learned by a refinement-based ∂ILP.

The code lives in four subpackages: ``hilp.logic`` (rule files, clingo, simulation; no torch),
``hilp.learner`` (the torch ∂ILP), ``hilp.envs`` (gymnasium environments) and ``hilp.agents``.
This package holds the command-line front door (``hilp`` / ``python -m hilp``).
"""

__version__ = "0.1.0"

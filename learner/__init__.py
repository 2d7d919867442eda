"""Torch ∂ILP: learns rule files from transition logs (issue 4)."""

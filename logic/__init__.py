"""Rule files, clingo grounding, simulation and refinement. No torch, no gymnasium."""

"""Input edges: files other than the case file (trajectories, ...)."""

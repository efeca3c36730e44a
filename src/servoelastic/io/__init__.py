"""Input edges that read files other than the case file (each module one format)."""

"""Input edges: files other than the case file (trajectories, OpenRocket designs (.ork),
RASP motors (.eng), ...).

Nothing here is imported by ``import servoelastic``; the CLI imports it on demand.
"""

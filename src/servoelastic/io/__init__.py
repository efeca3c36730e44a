"""Input edge for other tools' files: OpenRocket designs (.ork) and RASP motors (.eng).

Nothing here is imported by ``import servoelastic``; the CLI imports it on demand.
"""

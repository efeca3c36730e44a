"""Input edges: files other than the case file (trajectories, OpenRocket designs (.ork),
RASP motors (.eng), ...).

Nothing here is imported by ``import servoelastic``; the CLI imports it on demand.
"""


def is_number(text: str) -> bool:
    """Whether ``text`` reads as a float (a data row's first field, not a header or name)."""
    try:
        float(text)
    except ValueError:
        return False
    return True

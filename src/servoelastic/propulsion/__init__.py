"""Propulsion: thrust as an axial load on the beam, the follower force, thrust-vector control.

Submodules (imported on demand, so ``import servoelastic`` stays cheap):
:mod:`.data` (the frozen input), :mod:`.axial` (the quasi-static axial force with inertia
relief), :mod:`.modal` (the loaded terms projected on the free-free modes). The geometric
stiffness of the beam itself is :mod:`servoelastic.structure.geometric`. See docs/thrust.md.
"""

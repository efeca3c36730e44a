"""Studies at scale: Monte Carlo and parameter maps of a case's ``[study]`` section.

``sampling`` (sample ``i`` as a pure function of the seed and ``i``), ``parameters``
(``[study]`` to a design, a sample to ``--set`` strings), ``evaluate`` (the quantities of
interest of a sample and a chunk), ``executors`` (process pool or Dask), ``store`` (atomic
chunk files, resumable), ``summary`` (probability, quantiles, sensitivities), ``report``
and ``run`` (the study on disk). Nothing here is imported by ``import servoelastic``.
"""

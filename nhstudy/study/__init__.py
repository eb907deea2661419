"""A study file in, an immutable :class:`~nhstudy.study.load.Study` out (``load``): its
simulations, solutions, checks, formulations and report settings, with each analysis's own section
(equilibria, sweeps, claims) validated by that analysis's spec module."""

"""The command line, thin commands on top of the pipeline: the main group and the study commands
(``commands``), ``validate``, ``report`` and ``compare``, ``grade`` and ``handout`` (``grading``) and
``cache``. The console entry point is :func:`main`."""
from .commands import main

__all__ = ["main"]

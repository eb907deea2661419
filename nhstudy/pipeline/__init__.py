"""`nhstudy run` as a sequence of stages (``run``): load, derive, compile, simulate, check, the
analyses, the report; the output folder checked before any work and swapped in whole (``outdir``);
an unchanged run replayed from the cache (``replay``)."""

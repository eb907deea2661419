"""What the pipeline hands to each analysis stage (equilibria, claims, ...), and what they hand back.

Stages read the context and return plain records; they never mutate the model or the derivation.
A stage that plots writes its figure files under ``ctx.out_dir / "figures"`` and appends a figure
record ({"section", "key", "title", "svg", "png"}, paths relative to ``ctx.out_dir``) to ``ctx.figures``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

__all__ = ["StudyContext"]


@dataclass
class StudyContext:
    study: Any                      # the parsed study (nhstudy.study.load.Study)
    model: Any                      # nhstudy.input.model.Model with the study's parameters applied
    derivation: Any                 # nhstudy.derive.Derivation
    problem: Any = None             # NumericProblem of the primary (lagrange_dalembert) equations
    problems: dict = field(default_factory=dict)      # formulation -> NumericProblem
    simulations: dict = field(default_factory=dict)   # name -> simulation result (record + arrays)
    equilibria: dict = field(default_factory=dict)    # name -> equilibria record (results.json form)
    sweeps: dict = field(default_factory=dict)        # name -> sweep record (results.json form)
    out_dir: Path | None = None     # the staging directory of this run's report
    figures: list = field(default_factory=list)
    log: Callable[[str], None] = lambda message: None
    seed: int = 20261212            # for every random admissible state, so runs are reproducible
    draw: bool = True               # figures are drawn only when a report format shows them
    stages: Any = None              # nhstudy.cache.stages.StageCache of the run (None: nothing reused)
    # on_record(section, record): each record of a section as soon as it is made (a claim once decided),
    # for what the run does with it before the stage ends (the PDF's formulas drawn meanwhile)
    on_record: Callable[[str, dict], None] | None = None

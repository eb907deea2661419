"""The input stage: a system file in, an immutable symbolic :class:`~nhstudy.input.model.Model` out.
The safe expression language (``expr``), loading and validating a system file (``model``) with the
checks that need the whole file (``model_checks``), the symbolic size and time budgets (``budget``)
and the rigid-body front end (``bodies``), which is read into the same Model as a hand-written file."""

"""The verification analyses beside simulate, equilibria, sweeps and claims: measured figures and
pass/fail checks of drift and formulation agreement (``drift``), closed-form trajectories
(``solutions``), declared symmetries and invariants (``symmetry``), and the checks a study adds from
its symmetries and must-hold claims (``study``). Records out, for the report."""

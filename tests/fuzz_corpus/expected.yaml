# file: {command: validate | derive | run, exit: status, says: [words the output must contain]}
# run: with --format json --quiet --time-limit (time_limit, default 20) into a fresh folder, or
# into what `out:` makes (a dangling symbolic link, a regular file, a folder under a read-only parent).
# generate: an input made by the test instead of kept here (too large to keep).

# -- tracebacks instead of exit 2 -------------------------------------------------------------------
list_as_coordinate.yaml: {command: validate, exit: 2, says: ["coordinates[0]: found ['x']; expected a name"]}
list_as_formulation.yaml: {command: validate, exit: 2, says: ["formulations[0]: found ['hamiltonian']"]}
list_as_claim_name.yaml: {command: validate, exit: 2, says: ["claims[0].name: found ['a']", "claims[1].trace"]}
nul_in_title.yaml: {command: validate, exit: 2, says: ["nul_in_title.yaml:2", "control character U+0000"]}
nul_escape_in_title.yaml: {command: validate, exit: 2, says: ["nul_escape_in_title.yaml:2", "a string contains the control character U+0000"]}
int_400_digits.yaml: {command: validate, exit: 2, says: ["int_400_digits.yaml:2", "integer of 400 digits"]}
int_5000_digits.yaml: {command: validate, exit: 2, says: ["integer of 5000 digits"]}
nested_1000_deep.yaml: {command: validate, exit: 2, says: ["nested_1000_deep.yaml:2", "nested deeper than 64 levels"]}
int_tag_title.yaml: {command: validate, exit: 2, says: ["int_tag_title.yaml:2", "explicit tag '!!int'"]}
empty_system.yaml: {command: validate, exit: 2, says: ["empty_system.yaml:2: system: found nothing (null)"]}
family_without_values.yaml: {command: validate, exit: 2, says: ["equilibria[0].family", "'values' is missing"]}
out_dangling_symlink.yaml: {command: run, out: dangling_symlink, exit: 2, says: ["is a symbolic link", "does not exist"]}
out_unwritable_parent.yaml: {command: run, out: unwritable_parent, exit: 2, says: ["cannot be created", "nothing was run"]}
simulation_name_too_long_for_a_file.yaml: {command: run, exit: 2, says: ["simulations[0].name", "(at most 64)"]}
out_regular_file.yaml: {command: run, out: regular_file, exit: 2, says: ["is a regular file, not a directory"]}

# -- work without bounds ----------------------------------------------------------------------------
billion_laughs_title.yaml: {command: validate, exit: 2, says: ["aliases expand to 8335593975 nodes from 38 written"]}
huge_file: {generate: sparse_5gb, command: validate, exit: 2, says: ["larger than the limit 2000000"]}
binomial_64.yaml: {command: validate, exit: 2, says: ["potential: multiplied out", "more than 20000 terms"]}
exponential_tower.yaml: {command: validate, exit: 2, says: ["potential: exp(exp(10)) is too large a number"]}
number_tower_inside_sin.yaml: {command: derive, exit: 2, says: ["kinetic: exp(exp(10)) is too large a number"]}
number_distributed_by_a_power.yaml: {command: derive, exit: 2, says: ["kinetic: (", "would hold numbers beyond the floats", "potential: exponent -67"]}
numbers_beyond_the_floats_when_expanded.yaml: {command: derive, exit: 2, says: ["kinetic: (x + 1", "**23 would hold numbers beyond the floats"]}
atan2_of_zeros.yaml: {command: validate, exit: 2, says: ["kinetic: atan2(0, 0) is not a defined real number"]}
sin_nested_150.yaml: {command: validate, exit: 2, says: ["potential: expression nested deeper than 100 levels"]}
definitions_squaring_chain.yaml: {command: validate, exit: 2, says: ["definitions.d12: written out", "1 problem(s)"]}
elimination_squaring_chain.yaml: {command: validate, exit: 2, says: ["constraints.holonomic[", "more than 20000 nodes"]}
stiff_integration.yaml: {command: run, time_limit: 3, exit: 1, says: ["simulation:s", "wall time, the limit of one simulation"]}
t_end_1e300.yaml: {command: run, time_limit: 3, exit: 1, says: ["simulation:s", "the limit of one simulation"]}
max_step_tiny.yaml: {command: validate, exit: 2, says: ["simulations[0].max_step", "steps of 1e-300", "at most 5e+07"]}
nan_parameter.yaml: {command: validate, exit: 2, says: ["parameters.m: found nan; expected a finite number"]}
samples_2e9.yaml: {command: validate, exit: 2, says: ["simulations[0].samples: found 2000000000", "at most 100000"]}

# -- failed integrations kill the run instead of being recorded ---------------------------------------
zero_mass.yaml: {command: run, exit: 2, says: ["simulations[0].initial", "mass matrix is singular", "nothing was run"]}
kinetic_missing_velocity.yaml: {command: validate, exit: 2, says: ["kinetic: does not involve dot(y)"]}
redundant_constraints.yaml: {command: run, exit: 2, says: ["constraint rows are dependent", "remove a redundant constraint"]}
huge_initial_velocity.yaml: {command: run, exit: 1, says: ["FAILED", "simulation:s"]}
blowup_overflow.yaml: {command: run, exit: 1, says: ["FAILED", "simulation:s", "stopped at t = 0.92"]}
nan_state_bdf.yaml: {command: run, exit: 1, says: ["FAILED", "BDF stopped at t = 0.92"]}
nan_initial_value.yaml: {command: validate, exit: 2, says: ["simulations[0].initial.x: found nan"]}

# -- wrong answers with exit 0 ----------------------------------------------------------------------
parameter_named_momentum.yaml: {command: validate, exit: 2, says: ["parameters.p_x", "momentum conjugate to the coordinate x"]}
definition_named_momentum.yaml: {command: validate, exit: 2, says: ["definitions.p_x", "momentum conjugate to the coordinate x"]}
parameter_named_multiplier.yaml: {command: validate, exit: 2, says: ["parameters.lambda_roll", "multiplier of the constraint roll"]}
unicode_time.yaml: {command: validate, exit: 2, says: ["non-ASCII character '𝐭'", "it would read as 't'"]}
duplicate_keys.yaml: {command: validate, exit: 2, says: ["duplicate_keys.yaml:2", "the key 'm' appears twice", "duplicate_keys.yaml:5", "the key 'kinetic' appears twice"]}
kinetic_zero.yaml: {command: validate, exit: 2, says: ["kinetic: found 0, which does not depend on any velocity"]}
kinetic_linear.yaml: {command: validate, exit: 2, says: ["kinetic: is linear in the velocities"]}
kinetic_cubic.yaml: {command: validate, exit: 2, says: ["kinetic: must be quadratic in the velocities"]}
inf_parameter.yaml: {command: validate, exit: 2, says: ["parameters.k: found inf; expected a finite number"]}
sqrt_minus_one.yaml: {command: validate, exit: 2, says: ["potential: the expression is not real"]}
not_real_at_parameters.yaml: {command: validate, exit: 2, says: ["sqrt(k - 2) is not a real number at the parameter values (k = 1)"]}
abs_potential_run.yaml: {command: run, exit: 0, says: []}

# -- systems used by the studies above ----------------------------------------------------------------
systems/tiny.yaml: {command: validate, exit: 0, says: ["ok:"]}
systems/redundant.yaml: {command: validate, exit: 0, says: ["ok:"]}
systems/quartic.yaml: {command: validate, exit: 0, says: ["ok:"]}
systems/stiff.yaml: {command: validate, exit: 0, says: ["ok:"]}
systems/abs_potential.yaml: {command: derive, exit: 0, says: ["sign(x)"]}

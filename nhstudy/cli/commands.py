"""The `nhstudy` command line. Every command runs inside one error boundary (nhstudy.core.boundary):
exit 2 with located messages for input, 1 for a failed check, 3 with one line for a bug, never a
traceback (``--debug`` shows one)."""
from __future__ import annotations

from ..core.boundary import install_start_handlers as _install_start_handlers

_install_start_handlers()      # before any heavy import: a signal at start-up is 130 / 143, no traceback

import json  # noqa: E402
import os  # noqa: E402
import signal  # noqa: E402
import sys  # noqa: E402

import click  # noqa: E402

from .. import LOADED_AT, __version__  # noqa: E402
from ..core.boundary import (EXIT_FAILED, EXIT_INPUT, EXIT_OK, _received, exit_program, fail_input, handle_sigterm,  # noqa: E402
                       interrupted_status, is_program, report_internal, restore_sigterm, signal_received)
from ..core.limits import (MAX_STAGE_SECONDS, TOTAL_FACTOR, StageTimeout, set_stage_seconds, set_total_seconds,  # noqa: E402
                     stage_seconds, start_total, stop_total, total_reached, total_seconds)
from ..core.errors import InputError  # noqa: E402
from .help import complete_bundled, exit_statuses  # noqa: E402

__all__ = ["main", "EXIT_OK", "EXIT_FAILED", "EXIT_INPUT"]


class _Guarded(click.Group):
    """A group whose commands end with an exit status and a message, never a traceback."""

    def main(self, *args, **kwargs):
        if not is_program():             # called from Python (tests, CliRunner): click's own ending
            return super().main(*args, **kwargs)
        try:
            super().main(*args, **kwargs)
            code = EXIT_OK
        except SystemExit as exc:
            code = exc.code
        exit_program(code)               # no slow teardown, during which a signal would be -15

    def invoke(self, ctx):
        previous = handle_sigterm()      # SIGTERM unwinds like Ctrl-C while a command runs
        _received.clear()
        debug = bool(ctx.params.get("debug"))
        limit = stage_seconds()          # --time-limit holds for this command only
        try:
            out = super().invoke(ctx)
            _exit_if_signalled()
            return out
        except (click.exceptions.Exit, click.ClickException, click.exceptions.Abort, SystemExit) as exc:
            if getattr(exc, "code", getattr(exc, "exit_code", None)) not in (130, 143):
                _exit_if_signalled()     # a signal that a library swallowed is still an interruption
            raise
        except InputError as exc:
            fail_input(exc)
        except StageTimeout as exc:
            if total_reached():
                click.echo(f"error: {exc}; the run reached its total time limit ({total_seconds():g} s): raise "
                           f"--total-time-limit or make the input smaller", err=True)
            else:
                click.echo(f"error: {exc}; raise --time-limit (now {stage_seconds():g} s) or make the input smaller",
                           err=True)
            sys.exit(EXIT_INPUT)
        except KeyboardInterrupt as exc:
            click.echo("\nnhstudy: interrupted", err=True)
            sys.exit(interrupted_status(exc))
        except BrokenPipeError:
            _quiet_closed_pipe()
            sys.exit(EXIT_CLOSED_PIPE)
        except BaseException as exc:  # noqa: BLE001 - the last boundary: a bug, reported in one line
            if _no_real_closed_form(exc):
                click.echo(f"error: {exc}: a derived expression has no real closed form (an elimination whose "
                           f"roots are complex, the square root of a quantity that is negative); check the "
                           f"system file's eliminations and square roots\n1 problem found; nothing was written.",
                           err=True)
                sys.exit(EXIT_INPUT)
            sys.exit(report_internal(exc, debug))
        finally:
            set_stage_seconds(limit)
            restore_sigterm(previous)


def _no_real_closed_form(exc) -> bool:
    """An expression the input made complex, found only when a derived result is written out in the
    real expression language (nhstudy.input.expr, if loaded: the check must not import sympy)."""
    expr = sys.modules.get("nhstudy.input.expr")
    return expr is not None and isinstance(exc, expr.ExprError) and "became complex" in str(exc)


EXIT_CLOSED_PIPE = 141      # 128 + SIGPIPE: what a shell shows for a program whose reader went away


def _quiet_closed_pipe():
    """The reader of standard output went away (``nhstudy list | head -1``): what is still buffered
    goes nowhere, and nothing is said (the reader is gone; a message would only clutter stderr)."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):       # no real file behind stdout (a test runner's buffer)
        pass


def _exit_if_signalled():
    sig = signal_received()
    if sig is not None:
        click.echo("\nnhstudy: interrupted", err=True)
        sys.exit(143 if sig == signal.SIGTERM else 130)


def _set_time_limit(ctx, param, value):
    if value is not None:
        set_stage_seconds(value)
    return value


def time_limit_option(stages: str):
    """``--time-limit`` for a command whose stages are ``stages`` (its help names them)."""
    def option(f):
        return click.option("--time-limit", type=click.FloatRange(min=0, min_open=True, max=MAX_STAGE_SECONDS),
                            default=None, metavar="SECONDS",
                            callback=_set_time_limit, expose_value=False, is_eager=True,
                            help=f"Seconds each stage may take ({stages}; default {stage_seconds():g}, at most "
                                 f"{MAX_STAGE_SECONDS:g}). Past it, the stage stops with a message (exit 2).")(f)
    return option


RUN_STAGES = "loading, deriving, each simulation, each claim, each sweep point ..."
DERIVE_STAGES = "loading the system, then deriving its equations"
VALIDATE_STAGES = "reading and checking each file, including its symbolic checks"


@click.group(cls=_Guarded, context_settings={"help_option_names": ["-h", "--help"]},
             epilog=exit_statuses("0 done (COMMAND --help gives each command's own);",
                                  "1 a check failed (run), a regression (run, compare), a submission not graded;",
                                  "2 invalid input or usage, or a limit reached;"))
@click.version_option(__version__, prog_name="nhstudy")
@click.option("--debug", is_flag=True, help="Show the traceback of an internal error (exit 3).")
def main(debug):
    """Derive, integrate and check constrained mechanical systems from YAML files."""
    _check_backend_variable()
    from ..cache import check_limit, keep_within_limit
    check_limit()                # NHSTUDY_CACHE_MAX is a size, or the command stops here (exit 2)
    click.get_current_context().call_on_close(keep_within_limit)     # after every command: within it


BACKENDS = ("llvm", "lambda", "numpy", "c")


def _check_backend_variable():
    """NHSTUDY_BACKEND names a backend this machine has, or the command stops here (exit 2)."""
    name = os.environ.get("NHSTUDY_BACKEND")
    if not name:
        return
    if name not in BACKENDS:
        click.echo(f"error: NHSTUDY_BACKEND={name!r}: unknown backend; expected one of {', '.join(BACKENDS)} "
                   f"(or unset it for the default)", err=True)
        sys.exit(EXIT_INPUT)
    if name == "c":
        from ..numeric.native import native_unavailable
        why = native_unavailable()
        if why:
            click.echo(f"error: NHSTUDY_BACKEND=c: the c backend is not available here: {why}; "
                       f"unset NHSTUDY_BACKEND for the default backend", err=True)
            sys.exit(EXIT_INPUT)


@main.command(epilog=exit_statuses("0 the equations were printed;", "2 invalid system file or a time limit reached;"))
@click.argument("system", shell_complete=complete_bundled("systems"))
@click.option("--format", "fmt", type=click.Choice(["text", "latex", "json"]), default="text", show_default=True)
@time_limit_option(DERIVE_STAGES)
def derive(system, fmt):
    """Print the equations of motion of SYSTEM (a path or a bundled system's name)."""
    from ..derive import derive as run_derive
    from ..derive.record import derivation_record, latex_blocks
    from ..input.model import load_system
    try:
        model = load_system(system)
    except InputError as exc:
        fail_input(exc)
    der = run_derive(model)
    if fmt == "json":
        click.echo(json.dumps(derivation_record(der), indent=2))
    elif fmt == "latex":
        for name, blocks in latex_blocks(der, max_ops=10**9).items():
            click.echo(f"% {name}")
            for b in blocks:
                click.echo(f"% {b['label']}\n\\[ {b['latex']} \\]")
            click.echo("")
    else:
        click.echo(_text_report(derivation_record(der)))


def _text_report(rec) -> str:
    lines = [f"{rec['title']} ({rec['system']})", f"coordinates: {', '.join(rec['coordinates'])}"]
    for k, v in rec["eliminated"].items():
        lines.append(f"eliminated:  {k} = {v}")
    lines.append(f"energy:      E = {rec['energy']}")
    for name, c in rec["constraints"].items():
        lines.append(f"constraint {name}: {c['kind']}, {c['expr']} = 0 ({c.get('detail', '')})")
    lines.append("mass matrix M(q):")
    lines += [f"  [{', '.join(r)}]" for r in rec["mass_matrix"]]
    lines.append("forcing f(q, dot(q), t):")
    lines += [f"  {q}: {f}" for q, f in zip(rec["coordinates"], rec["forcing"])]
    if rec.get("multipliers"):
        lines.append("multipliers (constraint forces):")
        lines += [f"  lambda_{k} = {v}" for k, v in rec["multipliers"].items()]
    if rec.get("accelerations"):
        lines.append("accelerations on the constraint distribution:")
        lines += [f"  ddot({k}) = {v}" for k, v in rec["accelerations"].items()]
    if rec.get("manipulator"):
        m = rec["manipulator"]
        lines.append("manipulator form M q'' + C q' + g = u:")
        lines.append(f"  C = {m['coriolis']}")
        lines.append(f"  g = {m['gravity']}")
        lines.append(f"  u = {m['inputs']}")
    if rec.get("hamiltonian"):
        h = rec["hamiltonian"]
        lines.append(f"Hamiltonian H = {h['H']}")
        forced = bool(h.get("constraint_forces"))
        for k, v in h["equations"].items():
            # the constraint forces act on each momentum: dot(p_q) = -dH/dq + Q_q + (A^T lambda)_q
            force = f"(A^T lambda)_{k[6:-1]}" if forced and k.startswith("dot(p_") else ""
            lines.append(f"  {k} = {force if v == '0' and force else v + (' + ' + force if force else '')}")
    lines.append("formulations: " + ", ".join(f"{k} ({v})" for k, v in rec["formulations"].items()))
    return "\n".join(lines)


@main.command(epilog=exit_statuses("0 every file is valid;", "2 some file has a problem (each one is listed) or a "
                                                           "time limit was reached;"))
@click.argument("files", nargs=-1, required=True, metavar="FILE...", type=click.Path())
@click.option("--json", "as_json", is_flag=True,
              help="Print the problems on stdout as JSON records (file, line, path, message), nothing else.")
@time_limit_option(VALIDATE_STAGES)
def validate(files, as_json):
    """Check FILES (systems, studies, assignments, submissions) and report every problem in every file."""
    from .validate import problems_found, validate_file, validation_record
    found = {f: validate_file(f) for f in files}
    problems = [p for ps in found.values() for p in ps]
    from .ci import annotate_problems
    annotate_problems(problems, err=as_json)
    if as_json:
        click.echo(json.dumps(validation_record(found), indent=2, ensure_ascii=False))
    else:
        for f, ps in found.items():
            if not ps:
                click.echo(f"ok: {f}")
        for p in problems:
            click.echo(f"error: {p}", err=True)
        if problems:
            n_files = len({p.file for p in problems})
            click.echo(f"{problems_found(len(problems))} in {n_files} file{'s' if n_files != 1 else ''}.", err=True)
    if problems:
        sys.exit(EXIT_INPUT)


RUN_FORMATS = ("html", "pdf", "json", "junit")


@main.command(epilog=exit_statuses(
    "0 every check passed (a refuted claim without must_hold is a finding, not a failure);",
    "1 a check failed, a must_hold claim was not confirmed, or a regression against --baseline;",
    "2 invalid input, an output folder that cannot be used, or a time limit reached;"))
@click.argument("study", shell_complete=complete_bundled("studies"))
@click.option("--out", "out_dir", type=click.Path(), metavar="DIRECTORY", default=None,
              help="Output directory (default: reports/<study name>/).")
@click.option("--format", "fmt", default=None, metavar="FORMATS",
              help="Comma-separated formats: html,pdf,json,junit (default: the study's). results.json is always "
                   "written; junit adds junit.xml (one test case per check, claim and change against the baseline).")
@click.option("--baseline", type=click.Path(dir_okay=False), default=None,
              help="An older results.json to compare against (a regression exits 1).")
@click.option("--summary", "summary", type=click.Choice(["text", "json"]), default="text", show_default=True,
              help="json: also print the summary as a JSON record on stdout (the table stays on stderr).")
@click.option("--quiet", is_flag=True, help="No progress on stderr.")
@click.option("--workers", type=click.IntRange(1, 256), default=None,
              help="Worker processes for sweeps (a local dask cluster). Default: serial on fewer than 4 cores "
                   "or where the sweeps' estimated work would not pay back a cluster's start-up, else one per "
                   "core up to 8 (docs/commands.md).")
@click.option("--scheduler", default=None, metavar="ADDRESS",
              help="A dask.distributed scheduler address for sweeps (default: $NHSTUDY_SCHEDULER, else local).")
@time_limit_option(RUN_STAGES)
@click.option("--total-time-limit", type=click.FloatRange(min=0, min_open=True, max=TOTAL_FACTOR * MAX_STAGE_SECONDS),
              default=None, metavar="SECONDS",
              help=f"Seconds the whole run may take (default {TOTAL_FACTOR} x --time-limit). Past it, "
                   f"the stages left are not run, and the run ends with exit 2.")
def run(study, out_dir, fmt, baseline, summary, quiet, workers, scheduler, total_time_limit):
    """Run STUDY (a path or a bundled study's name) and write its report.

    Under GitHub Actions (GITHUB_ACTIONS=true) every failed check and regression is also an ::error
    annotation at its line of the study file, and the summary is appended to $GITHUB_STEP_SUMMARY.
    """
    formats = None
    if fmt:
        formats = [f.strip().lower() for f in fmt.split(",") if f.strip()]
        bad = [f for f in formats if f not in RUN_FORMATS]
        if bad:
            click.echo(f"error: --format: unknown format(s) {', '.join(bad)}; expected {', '.join(RUN_FORMATS)}",
                       err=True)
            sys.exit(EXIT_INPUT)
    command = "nhstudy " + " ".join(sys.argv[1:])
    set_total_seconds(total_time_limit)
    start_total()                # the whole run's budget: every stage's limit is capped by what is left
    try:
        # an unchanged run first, before the symbolic and numeric libraries are even imported
        from ..pipeline.replay import replay_run, run_inputs
        outcome = replay_run(run_inputs(study, formats, baseline), out_dir, quiet, command=command)
        if outcome is None:
            from ..pipeline.run import run_study
            outcome = run_study(study, out_dir=out_dir, formats=formats, baseline=baseline, quiet=quiet,
                                command=command, workers=workers, scheduler=scheduler, replay=False,
                                loaded_at=LOADED_AT)     # when nhstudy began to load: "startup"
    except InputError as exc:
        from .ci import annotate_problems
        annotate_problems(exc.problems, err=summary == "json")
        fail_input(exc)
    except KeyboardInterrupt as exc:
        click.echo("\nnhstudy: interrupted; nothing was written (a previous report in the output directory is intact)",
                   err=True)
        sys.exit(interrupted_status(exc))
    finally:
        stop_total()
        set_total_seconds(None)
    from .ci import ci_outputs
    ci_outputs(outcome, summary)
    sys.exit(outcome.exit_code)


@main.command(name="list", epilog=exit_statuses("0 listed;"))
@click.option("--json", "as_json", is_flag=True,
              help="Print a JSON record {kind: [{name, title, path, valid}]} on stdout instead of the table.")
def list_cmd(as_json):
    """List the bundled systems, studies and assignments."""
    from ..core.errors import load_yaml
    from ..core.resources import list_bundled
    listing = {}
    for kind in ("systems", "studies", "assignments"):
        listing[kind] = []
        for p in list_bundled(kind):
            try:
                title, valid = str((load_yaml(p).data or {}).get("title", "")), True
            except InputError:
                title, valid = "(invalid file)", False
            listing[kind].append({"name": p.stem, "title": title, "path": str(p), "valid": valid})
    if as_json:
        click.echo(json.dumps(listing, indent=2, ensure_ascii=False))
        return
    for kind, entries in listing.items():
        click.echo(f"{kind}:")
        for e in entries:
            click.echo(f"  {e['name']:24s} {e['title']}")


@main.command(name="schema", epilog=exit_statuses("0 printed;"))
@click.argument("kind", type=click.Choice(["system", "study", "assignment", "submission", "results"]))
def schema_cmd(kind):
    """Print the JSON Schema (draft 2020-12) of KIND: a system, study, assignment or submission file (for an
    editor: `nhstudy schema study > study.schema.json`, then `# yaml-language-server: $schema=study.schema.json`
    as a file's first line), or results (results.json, as `nhstudy report` checks it).

    An input file's schema is written from the key declarations its loader checks: the same keys allowed
    and required. The values (expressions, names, numbers) are checked by `nhstudy validate` only.
    """
    from ..report.jsonschema import results_json_schema
    from .schema import input_json_schema
    click.echo(json.dumps(results_json_schema() if kind == "results" else input_json_schema(kind), indent=2))


# `nhstudy compare A/results.json B/results.json` (issue 5): the command lives with the report code
from .compare import compare as _compare  # noqa: E402

main.add_command(_compare)

# `nhstudy report RESULTS_DIR`: render again from results.json, nothing computed
from .report import report as _report  # noqa: E402

main.add_command(_report)

# `nhstudy cache info|clear`
from .cache import cache as _cache  # noqa: E402

main.add_command(_cache)

# `nhstudy grade` and `nhstudy handout` (issue 9, teaching assignments)
from .grading import grade as _grade, handout as _handout  # noqa: E402

main.add_command(_grade)
main.add_command(_handout)


if __name__ == "__main__":  # pragma: no cover
    main()

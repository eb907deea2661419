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

from .. import __version__  # noqa: E402
from ..core.boundary import (EXIT_FAILED, EXIT_INPUT, EXIT_OK, _received, exit_program, fail_input, handle_sigterm,  # noqa: E402
                       interrupted_status, is_program, report_internal, restore_sigterm, signal_received)
from ..core.limits import (MAX_STAGE_SECONDS, TOTAL_FACTOR, StageTimeout, set_stage_seconds, set_total_seconds,  # noqa: E402
                     stage_seconds, start_total, stop_total, total_reached, total_seconds)
from ..core.errors import InputError  # noqa: E402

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


def time_limit_option(f):
    return click.option("--time-limit", type=click.FloatRange(min=0, min_open=True, max=MAX_STAGE_SECONDS),
                        default=None,
                        callback=_set_time_limit, expose_value=False, is_eager=True,
                        help=f"Seconds each stage may take (loading, deriving, each simulation, each claim, each "
                             f"sweep point ...; default {stage_seconds():g}, at most {MAX_STAGE_SECONDS:g}). Past "
                             f"it, the stage stops with a message.")(f)


@click.group(cls=_Guarded, context_settings={"help_option_names": ["-h", "--help"]})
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


@main.command()
@click.argument("system")
@click.option("--format", "fmt", type=click.Choice(["text", "latex", "json"]), default="text", show_default=True)
@time_limit_option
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


@main.command()
@click.argument("files", nargs=-1, required=True)
@time_limit_option
def validate(files):
    """Check FILES (systems, studies, assignments, submissions) and report every problem in every file."""
    from .validate import validate_file
    problems = []
    for f in files:
        found = validate_file(f)
        problems += found
        if not found:
            click.echo(f"ok: {f}")
    for p in problems:
        click.echo(f"error: {p}", err=True)
    if problems:
        click.echo(f"{len(problems)} problem(s) in {len({p.file for p in problems})} file(s).", err=True)
        sys.exit(EXIT_INPUT)


@main.command()
@click.argument("study")
@click.option("--out", "out_dir", default=None, help="Output directory (default: reports/<study name>/).")
@click.option("--format", "fmt", default=None, help="Comma-separated formats: html,pdf,json (default: the study's).")
@click.option("--baseline", default=None, help="An older results.json to compare against (a regression exits 1).")
@click.option("--quiet", is_flag=True, help="No progress on stderr.")
@click.option("--workers", type=click.IntRange(1, 256), default=None,
              help="Worker processes for sweeps (a local dask cluster; default: one per core).")
@click.option("--scheduler", default=None,
              help="A dask.distributed scheduler address for sweeps (default: $NHSTUDY_SCHEDULER, else local).")
@time_limit_option
@click.option("--total-time-limit", type=click.FloatRange(min=0, min_open=True, max=TOTAL_FACTOR * MAX_STAGE_SECONDS),
              default=None, help=f"Seconds the whole run may take (default {TOTAL_FACTOR} x --time-limit). Past it, "
                                 f"the stages left are not run, and the run ends with exit 2.")
def run(study, out_dir, fmt, baseline, quiet, workers, scheduler, total_time_limit):
    """Run STUDY (a path or a bundled study's name) and write its report."""
    formats = None
    if fmt:
        formats = [f.strip().lower() for f in fmt.split(",") if f.strip()]
        bad = [f for f in formats if f not in ("html", "pdf", "json")]
        if bad:
            click.echo(f"error: --format: unknown format(s) {', '.join(bad)}; expected html, pdf, json", err=True)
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
                                command=command, workers=workers, scheduler=scheduler, replay=False)
    except InputError as exc:
        fail_input(exc)
    except KeyboardInterrupt as exc:
        click.echo("\nnhstudy: interrupted; nothing was written (a previous report in the output directory is intact)",
                   err=True)
        sys.exit(interrupted_status(exc))
    finally:
        stop_total()
        set_total_seconds(None)
    sys.exit(outcome.exit_code)


@main.command(name="list")
def list_cmd():
    """List the bundled systems, studies and assignments."""
    from ..core.errors import load_yaml
    from ..core.resources import list_bundled
    for kind in ("systems", "studies", "assignments"):
        click.echo(f"{kind}:")
        for p in list_bundled(kind):
            try:
                title = (load_yaml(p).data or {}).get("title", "")
            except InputError:
                title = "(invalid file)"
            click.echo(f"  {p.stem:24s} {title}")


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

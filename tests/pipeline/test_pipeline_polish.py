"""The pipeline's records for the report: equation blocks too large to typeset get their full text
in a file; declared symmetries are verified (a broken one fails the run); must_hold claims follow
the claims package's rule; the final summary on stderr; one stability chart per family."""
from __future__ import annotations

import io
import json
from pathlib import Path

import pytest
import sympy as sp

from nhstudy.input.expr import parse, sym, vel
from nhstudy.pipeline.run import run_study

ROOT = Path(__file__).resolve().parents[2]

# a pendulum of length l hanging from a cart: M and f derived by hand from
#   T = (m1 + m2)/2 x'^2 + m2 l cos(th) x' th' + m2 l^2/2 th'^2,  V = -m2 g l cos(th):
#   (m1 + m2) x'' + m2 l cos(th) th'' = m2 l sin(th) th'^2
#   m2 l cos(th) x'' + m2 l^2 th''     = -m2 g l sin(th)
CART = """\
name: cart
title: pendulum on a cart
parameters: {m1: 1, m2: 1, l: 1, g: 9.81}
coordinates: [x, th]
kinetic: (m1 + m2)/2*dot(x)**2 + m2*l*cos(th)*dot(x)*dot(th) + m2*l**2/2*dot(th)**2
potential: -m2*g*l*cos(th)
"""
m1, m2, l, g, th = (sym(n) for n in ("m1", "m2", "l", "g", "th"))
M_HAND = sp.Matrix([[m1 + m2, m2 * l * sp.cos(th)], [m2 * l * sp.cos(th), m2 * l ** 2]])
F_HAND = sp.Matrix([m2 * l * sp.sin(th) * vel("th") ** 2, -m2 * g * l * sp.sin(th)])

STUDY = """\
title: equations only
system: cart.yaml
formulations: [lagrange_dalembert]
report: {formats: [json]}
"""


def _run(tmp_path, system, study, name="s", **kw):
    (tmp_path / "sys.yaml").write_text(system)
    p = tmp_path / f"{name}.yaml"
    p.write_text(study.replace("cart.yaml", "sys.yaml"))
    err = io.StringIO()
    out = run_study(str(p), out_dir=tmp_path / name, formats=["json"], stream=err, **kw)
    return out, json.loads((tmp_path / name / "results.json").read_text()), err.getvalue()


def _eom(results):
    return next(b for b in results["equations"]["lagrange_dalembert"] if b["label"] == "equations of motion")


def test_a_block_too_large_to_typeset_has_its_full_expression_in_a_file(tmp_path, monkeypatch):
    import nhstudy.report.sections as sections
    ops_hand = sum(int(sp.count_ops(e)) for e in list(M_HAND) + list(F_HAND))
    monkeypatch.setattr(sections, "MAX_OPS", ops_hand - 1)      # just too large
    out, r, _ = _run(tmp_path, CART, STUDY)
    b = _eom(r)
    assert b["ops"] == ops_hand                      # the whole matrix and the forcing, not 0
    assert b["latex"] is None or b["ops"] > sections.MAX_OPS
    assert b["file"] == "equations/lagrange_dalembert_1.txt"
    lines = (out.out_dir / b["file"]).read_text().splitlines()
    got = {}
    for ln in lines:
        if "] = " in ln:
            lhs, rhs = ln.split(" = ", 1)
            got[lhs] = parse(rhs)
    want = {f"M[{i + 1},{j + 1}]": M_HAND[i, j] for i in range(2) for j in range(2)}
    want.update({f"f[{i + 1}]": F_HAND[i] for i in range(2)})
    assert set(got) == set(want)
    for k, e in want.items():
        assert sp.simplify(got[k] - e) == 0, k


def test_a_block_small_enough_is_typeset_and_has_no_file(tmp_path):
    out, r, _ = _run(tmp_path, CART, STUDY)
    b = _eom(r)
    assert b["ops"] == sum(int(sp.count_ops(e)) for e in list(M_HAND) + list(F_HAND))
    assert b["file"] is None and b["latex"].startswith(r"\begin{bmatrix}")
    assert not (out.out_dir / "equations").exists()


SLIDER = """\
name: slider
title: a mass on a line
parameters: {m: 1, k: {k}}
coordinates: [x]
kinetic: m/2*dot(x)**2
potential: k/2*x**2
symmetries:
  - name: x_translation
    generator: {{x: 1}}
invariants:
  momentum: m*dot(x)
"""
SLIDER_STUDY = """\
title: a slider
system: cart.yaml
{params}report: {{formats: [json]}}
"""


def test_declared_symmetry_that_holds_is_a_passed_check(tmp_path):
    out, r, _ = _run(tmp_path, SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}"),
                     SLIDER_STUDY.format(params=""))
    assert out.exit_code == 0 and r["passed"] is True
    assert r["symmetries"]["x_translation"]["verified"] is True       # k = 0: V = 0
    assert r["invariants"]["momentum"]["invariant_under"] == {"x_translation": True}
    c = next(c for c in r["checks"] if c["name"] == "symmetry:x_translation")
    assert c["passed"] is True


def test_broken_declared_symmetry_fails_the_run(tmp_path):
    out, r, err = _run(tmp_path, SLIDER.replace("{k}", "2").replace("{{", "{").replace("}}", "}"),
                       SLIDER_STUDY.format(params=""))
    assert out.exit_code == 1 and r["passed"] is False
    rec = r["symmetries"]["x_translation"]
    assert rec["verified"] is False and rec["preserves"]["potential"] is False
    c = next(c for c in r["checks"] if c["name"] == "symmetry:x_translation")
    assert c["passed"] is False and "k*x" in c["detail"]              # L_xi V = k x, by hand
    assert "FAILED     symmetry:x_translation" in err                 # and the summary says so


def test_symmetry_broken_only_by_the_studys_parameters_is_recorded_not_failed(tmp_path):
    # the system file asserts the symmetry at its own values (k = 0); the study moves k off them
    out, r, _ = _run(tmp_path, SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}"),
                     SLIDER_STUDY.format(params="parameters: {k: 3}\n"))
    rec = r["symmetries"]["x_translation"]
    assert rec["verified"] is False and rec["asserted"] is False and "k = 0" in rec["note"]
    c = next(c for c in r["checks"] if c["name"] == "symmetry:x_translation")
    assert c["passed"] is None and c["status"] == "not_applicable"
    assert out.exit_code == 0


def test_symmetry_used_by_an_equilibria_entry_is_asserted_at_the_studys_values():
    from types import SimpleNamespace

    from nhstudy.input.model import load_system
    from nhstudy.checks.study import symmetries_record
    import tempfile
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / "slider.yaml"
        p.write_text(SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}"))
        model = load_system(p).with_parameters({"k": 3})
        study = SimpleNamespace(model=model, parameters={"k": 3}, system_path=str(p),
                                equilibria=[{"name": "moving", "symmetries": ["x_translation"]}])
        rec = symmetries_record(study)["symmetries"]["x_translation"]
        assert rec["asserted"] is True and rec["used_by"] == ["moving"]
        study.equilibria = None
        assert symmetries_record(study)["symmetries"]["x_translation"]["asserted"] is False


MUST = """\
title: must_hold
system: {system}
report: {{formats: [json]}}
claims:
  - name: turning rate is constant
    rate: dot(phi)
    equals: 0
    must_hold: {must}
"""


@pytest.mark.parametrize("must, code", [("true", 1), ("false", 0)])
def test_an_undetermined_must_hold_claim_fails_the_run(tmp_path, monkeypatch, must, code):
    import nhstudy.claims.rate as rate

    def cannot(spec, env, assume):
        raise RuntimeError("no way to decide")

    monkeypatch.setattr(rate, "check", cannot)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")      # a patched check: its result must not be stored
    p = tmp_path / "s.yaml"
    p.write_text(MUST.format(system=ROOT / "systems" / "knife_edge.yaml", must=must))
    out = run_study(str(p), out_dir=tmp_path / "out", formats=["json"], quiet=True)
    r = json.loads((tmp_path / "out" / "results.json").read_text())
    assert [c["verdict"] for c in r["claims"]] == ["undetermined"]
    failed = [c["name"] for c in r["checks"] if c["passed"] is False]
    assert failed == (["claim:turning rate is constant"] if must == "true" else [])
    assert out.exit_code == code


def test_summary_table_and_quiet(tmp_path):
    system = SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}")
    out, r, err = _run(tmp_path, system, SLIDER_STUDY.format(params=""))
    tail = err[err.index("\nsummary\n"):]
    assert f"checks     {len(r['checks'])}: {len(r['checks'])} passed, 0 failed" in tail
    assert f"report     {out.out_dir / 'results.json'}" in tail and "result     passed (exit 0)" in tail
    _, _, quiet = _run(tmp_path, system, SLIDER_STUDY.format(params=""), name="q", quiet=True)
    assert quiet == ""                                   # --quiet and all passed: nothing at all
    _, _, quiet = _run(tmp_path, system.replace("k: 0", "k: 2"), SLIDER_STUDY.format(params=""), name="f",
                       quiet=True)
    assert "FAILED     symmetry:x_translation" in quiet and "result     FAILED (exit 1)" in quiet
    assert "nhstudy:" not in quiet                       # no progress lines


def test_short_integration_prints_no_bar_in_a_non_tty(tmp_path):
    study = """\
title: a short run
system: sys.yaml
simulations:
  - {name: s, initial: {x: 1, dot(x): 0}, t_end: 1, samples: 20}
report: {formats: [json]}
"""
    system = SLIDER.replace("{k}", "1").replace("{{", "{").replace("}}", "}").split("symmetries:")[0]
    _, _, err = _run(tmp_path, system, study)
    assert "simulating s" in err and "[#" not in err and "%" not in err


def test_the_report_shows_the_symmetries_and_a_failed_one_stands_out(tmp_path):
    from nhstudy.report import write_report
    out, r, _ = _run(tmp_path, SLIDER.replace("{k}", "2").replace("{{", "{").replace("}}", "}"),
                     SLIDER_STUDY.format(params=""))
    write_report(r, out.out_dir, {"html"})
    html = (out.out_dir / "report.html").read_text()
    sec = html[html.index("<h3>Symmetries</h3>"):]
    row = sec[sec.index('<tr class="row-bad">'):]
    row = row[:row.index("</tr>")]
    assert "x_translation" in row and "not a symmetry" in row and "does not preserve potential" in row
    inv = html[html.index("<h3>Invariants</h3>"):]
    inv = inv[:inv.index("</table>")]
    cells = [c.split("</td>")[0].strip() for c in inv.split("<tr>")[-1].split("<td>")[1:]]
    assert cells[0].endswith("momentum</span>")
    assert cells[1:] == ["x_translation", "—"]                # m dot(x) is invariant under translation


@pytest.mark.parametrize("max_real, shown", [(7.146e-300, 0.0), (-3e-13, 0.0), (2e-3, 2e-3)])
def test_max_real_follows_the_eigenvalue_round_off_rule(max_real, shown):
    from nhstudy.report.sections import _point_row
    row = _point_row({"family": 1.4, "state": {}, "eigenvalues": [[max_real, 0.0], [0.0, 0.0]],
                      "max_real": max_real, "residual": 0.0, "stability": "spectrally_stable"})
    assert row["max_real"] == shown
    assert (row["eigenvalues"][0]["re"] == 0.0) is (shown == 0.0)   # the same rule as the column beside it


def test_summary_names_at_most_ten_findings_but_every_must_hold_one():
    from nhstudy.report.summary import summary_lines
    claims = [{"name": f"c{i}", "verdict": "refuted"} for i in range(14)]
    claims.append({"name": "must", "verdict": "undetermined", "must_hold": True})
    lines = summary_lines({"checks": [], "claims": claims}, Path("out"), ["report.html", "results.json"], 1)
    named = [ln.split()[1] for ln in lines if ln.lstrip().startswith(("refuted", "undetermined"))]
    assert len(named) == 10 and "must" in named
    assert any("… and 5 more" in ln for ln in lines)
    assert "  report     out/report.html (beside it: results.json)" in lines


def _family_record():
    pts = [{"family": v, "branch": 0, "status": "ok", "state": {"x": 0.0}, "omega": {}, "residual": 0.0,
            "eigenvalues": [[re, 1.0], [re, -1.0]], "max_real": re,
            "stability": "unstable" if re > 0 else "spectrally_stable"}
           for v, re in ((0.1, -0.5), (0.2, -0.1), (0.3, 0.2))]
    return {"points": pts, "family": {"name": "s", "values": [0.1, 0.2, 0.3]}, "tolerance": 1e-8, "ends": []}


def test_one_stability_chart_per_family_and_it_is_the_reports(tmp_path):
    from types import SimpleNamespace

    from nhstudy.report import write_report
    from nhstudy.pipeline.run import _drop_stability_strips
    (tmp_path / "figures").mkdir()
    figs = []
    for stem, title in (("fam_real", "fam: real parts of the reduced eigenvalues"), ("fam_stability", "fam: stability chart")):
        for ext in ("svg", "png"):
            (tmp_path / "figures" / f"{stem}.{ext}").write_text(
                '<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"></svg>' if ext == "svg" else "x")
        figs.append({"section": "equilibria", "key": stem, "title": title, "svg": f"figures/{stem}.svg",
                     "png": f"figures/{stem}.png"})
    ctx = SimpleNamespace(figures=list(figs))
    _drop_stability_strips(ctx, tmp_path)
    assert [f["key"] for f in ctx.figures] == ["fam_real"]
    assert not (tmp_path / "figures" / "fam_stability.svg").exists()
    write_report({"equilibria": {"fam": _family_record()}, "figures": ctx.figures}, tmp_path, {"html"})
    html = (tmp_path / "report.html").read_text()
    assert html.count('aria-label="stability along s"') == 1           # the report's own chart
    # its twin: with the equilibria package's strip left in, the report leaves its chart out
    for ext in ("svg", "png"):
        (tmp_path / "figures" / f"fam_stability.{ext}").write_text(
            '<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10"></svg>' if ext == "svg" else "x")
    write_report({"equilibria": {"fam": _family_record()}, "figures": figs}, tmp_path, {"html"})
    assert 'aria-label="stability along s"' not in (tmp_path / "report.html").read_text()


def test_an_interrupted_run_says_so_and_writes_nothing(tmp_path, monkeypatch):
    from click.testing import CliRunner

    import nhstudy.pipeline.run
    from nhstudy.cli.commands import main

    def interrupted(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(nhstudy.pipeline.run, "_simulate_all", interrupted)
    (tmp_path / "sys.yaml").write_text(SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}"))
    (tmp_path / "s.yaml").write_text(SLIDER_STUDY.format(params="").replace("cart.yaml", "sys.yaml"))
    result = CliRunner().invoke(main, ["run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "out"), "--quiet"])
    assert result.exit_code == 130 and "interrupted" in result.output
    assert not (tmp_path / "out").exists() and not list(tmp_path.glob(".out.staging-*"))


def test_claims_not_confirmed_are_explained_with_the_studys_reading(tmp_path):
    from nhstudy.report import write_report
    claims = [{"name": "(3.90) h*dot(f)", "kind": "rate", "verdict": "refuted", "measured": 1.2,
               "detail": "the difference is nonzero", "note": "the extraction prints h f; read as h dot(f)",
               "assume": {"alpha": "0"}},
              {"name": "(7) tricky", "kind": "identity", "verdict": "undetermined", "measured": None,
               "detail": "no sample point could be evaluated"},
              {"name": "(8) fine", "kind": "rate", "verdict": "confirmed", "measured": 0.0, "detail": "0"}]
    write_report({"claims": claims}, tmp_path, {"html"})
    html = (tmp_path / "report.html").read_text()
    part = html[html.index("<h3>Refuted and undetermined claims</h3>"):]
    assert "Reading: the extraction prints h f; read as h dot(f)." in part and "Checked with alpha = 0." in part
    assert "(7) tricky" in part and "No sample point could be evaluated." in part
    assert "(8) fine" not in part


def test_claims_progress_in_a_log_file_is_one_line_and_the_summary(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(MUST.format(system=ROOT / "systems" / "knife_edge.yaml", must="false"))
    err = io.StringIO()                                   # not a terminal
    run_study(str(p), out_dir=tmp_path / "out", formats=["json"], stream=err)
    text = err.getvalue()
    assert "nhstudy: claims (1 to check)" in text
    assert "claim turning rate is constant: confirmed" not in text    # no line per claim in a log
    assert "  claims     1: 1 confirmed" in text


def test_the_same_end_reason_at_both_ends_is_one_line():
    from nhstudy.report.sections import _merge_ends
    both = ["the family continues to the end of the requested range (2)",
            "the family continues to the end of the requested range (0.2)"]
    assert _merge_ends(both) == ["the family continues to the end of the requested range (0.2 and 2)"]
    different = ["fold at 0.754878: the branch turns back (two branches meet)",
                 "the family continues to the end of the requested range (0.05)"]
    assert _merge_ends(different) == different


def test_html_run_records_the_report_time_and_points_at_the_report(tmp_path):
    (tmp_path / "sys.yaml").write_text(SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}"))
    p = tmp_path / "s.yaml"
    p.write_text(SLIDER_STUDY.format(params="").replace("cart.yaml", "sys.yaml"))
    err = io.StringIO()
    out = run_study(str(p), out_dir=tmp_path / "out", formats=["html", "json"], stream=err)
    r = json.loads((tmp_path / "out" / "results.json").read_text())
    assert r["provenance"]["timings"]["report_html"] > 0 and "report_pdf" not in r["provenance"]["timings"]
    assert out.files == ["report.html", "results.json"] and (tmp_path / "out" / "report.html").is_file()
    assert f"report     {tmp_path / 'out' / 'report.html'} (beside it: results.json)" in err.getvalue()


@pytest.mark.parametrize("ref, hint", [("../systems/knife_edge.yaml", True), ("../systems/no_such.yaml", False)])
def test_a_copied_bundled_study_is_told_the_bundled_name(tmp_path, ref, hint):
    from nhstudy.cli.validate import validate_file
    p = tmp_path / "copied.yaml"
    p.write_text(f"title: copied\nsystem: {ref}\nreport: {{formats: [json]}}\n")
    problems = validate_file(str(p))
    assert len(problems) == 1 and "no such file next to copied.yaml" in str(problems[0])
    assert ("did you mean `system: knife_edge` (the bundled system)?" in str(problems[0])) is hint


def test_quiet_run_against_a_baseline_names_the_regression(tmp_path):
    system = SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}")
    _, r, _ = _run(tmp_path, system, SLIDER_STUDY.format(params=""), name="a")
    assert r["passed"] is True
    (tmp_path / "base.json").write_text(json.dumps(r))
    sys_bad = system.replace("k: 0", "k: 2")     # now the declared symmetry is broken: a new failure
    out, r2, quiet = _run(tmp_path, sys_bad, SLIDER_STUDY.format(params=""), name="b", quiet=True,
                          baseline=str(tmp_path / "base.json"))
    assert out.exit_code == 1 and r2["comparison"]["regressed"] is True
    assert "  REGRESSED  check symmetry:x_translation: passed" in quiet


def test_a_regression_is_not_shown_under_a_green_banner(tmp_path):
    from nhstudy.report import write_report
    results = {"passed": True, "checks": [{"name": "energy_drift:s", "passed": True, "measured": 1e-12, "limit": 1e-9}],
               "comparison": {"regressed": True, "changes": [{"area": "claim", "item": "c", "quantity": "verdict",
                                                             "old": "confirmed", "new": "refuted",
                                                             "status": "regressed", "note": ""}]}}
    write_report(results, tmp_path, {"html"})
    html = (tmp_path / "report.html").read_text()
    assert "verdict-fail" in html and "All checks passed, but the results regressed against the baseline" in html
    results["comparison"] = {"regressed": False, "changes": []}       # its twin
    write_report(results, tmp_path, {"html"})
    html = (tmp_path / "report.html").read_text()
    assert "verdict-pass" in html and ">All checks passed<" in html


def test_provenance_names_the_system_file_without_dot_dot(tmp_path):
    (tmp_path / "systems").mkdir()
    (tmp_path / "studies").mkdir()
    (tmp_path / "systems" / "slider.yaml").write_text(SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}"))
    p = tmp_path / "studies" / "s.yaml"
    p.write_text(SLIDER_STUDY.format(params="").replace("cart.yaml", "../systems/slider.yaml"))
    run_study(str(p), out_dir=tmp_path / "out", formats=["json"], quiet=True)
    r = json.loads((tmp_path / "out" / "results.json").read_text())
    system = next(f for f in r["provenance"]["files"] if f["role"] == "system")
    assert Path(system["path"]) == tmp_path / "systems" / "slider.yaml"


def test_a_missing_system_does_not_hide_a_typo_in_the_simulations(tmp_path):
    from nhstudy.cli.validate import validate_file
    p = tmp_path / "copied.yaml"
    p.write_text("title: copied\nsystem: nowhere.yaml\nsimulations:\n"
                 "  - {name: s, initial: {x: 0}, t_end: 1, mehtod: RK45}\n")
    problems = [str(q) for q in validate_file(str(p))]
    assert len(problems) == 2
    assert any("simulations[0].mehtod: unknown key 'mehtod' (did you mean 'method'?)" in q for q in problems)


def test_a_fraction_longer_than_a_line_is_written_term_by_term_with_the_same_value():
    from nhstudy.derive.record import LONG_FRACTION, _latex
    from nhstudy.report.mathml import split_top_level
    x, y, z = sp.symbols("x y z", real=True)
    den = x**2 + y**2 + 3 * z
    terms = [sp.sin(i * x) * y**i for i in range(1, 12)]
    e = sp.together(sum(terms) / den)                # one fraction, y (sum) / den: no line break in it
    assert len(sp.latex(e)) > LONG_FRACTION and isinstance(sp.fraction(e)[0], sp.Mul)
    pieces = split_top_level(_latex(e))
    assert len(pieces) == len(terms)
    written = {sp.latex(t / den) for t in terms}
    assert {p.lstrip("+ ").strip() for p in pieces} == written
    short = (x + y) / den
    assert _latex(short) == sp.latex(short)            # a fraction that fits stays as sympy writes it


def test_a_run_counts_its_start_and_its_equations_record_in_its_timings(tmp_path):
    # the time before the first stage (imports, the replay check; from when nhstudy began to load,
    # as the command line passes it) and the equations record are stage timings of their own, so the
    # timings add up to the run; a run called without a start (the Python API) has no "startup"
    import time
    (tmp_path / "sys.yaml").write_text(SLIDER.replace("{k}", "0").replace("{{", "{").replace("}}", "}"))
    p = tmp_path / "s.yaml"
    p.write_text(SLIDER_STUDY.format(params="").replace("cart.yaml", "sys.yaml"))
    began = time.perf_counter() - 1.5             # as if loading nhstudy had taken 1.5 s
    t0 = time.perf_counter()
    run_study(str(p), out_dir=tmp_path / "a", formats=["json"], stream=io.StringIO(), loaded_at=began)
    wall = time.perf_counter() - t0
    timings = json.loads((tmp_path / "a" / "results.json").read_text())["provenance"]["timings"]
    assert list(timings)[:2] == ["startup", "load"] and timings["startup"] >= 1.5
    assert timings["equations"] >= 0 and sum(timings.values()) <= wall + 1.5 + 0.01
    run_study(str(p), out_dir=tmp_path / "b", formats=["json"], stream=io.StringIO(), replay=False)
    timings = json.loads((tmp_path / "b" / "results.json").read_text())["provenance"]["timings"]
    assert "startup" not in timings and "equations" in timings

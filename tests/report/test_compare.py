"""Regression against a baseline: compare_results, its record and text, and `nhstudy compare`."""
from __future__ import annotations

import copy
import json

import pytest
from click.testing import CliRunner

from nhstudy.report import write_report
from nhstudy.report.compare import DRIFT_FACTOR, EIG_RTOL, compare_results
from nhstudy.report.example import sleigh_records



pytestmark = pytest.mark.usefixtures("strict_templates")

@pytest.fixture()
def base():
    return sleigh_records()


def changed(base, edit):
    new = copy.deepcopy(base)
    edit(new)
    return compare_results(base, new)


def statuses(comp):
    return {(c.area, c.item, c.quantity): c.status for c in comp.changes}


def test_identical_is_not_regressed(base):
    comp = compare_results(base, copy.deepcopy(base))
    assert not comp.regressed and comp.changes == []
    assert comp.compared > 60                       # checks, claims, drift figures, 63 family points …
    assert "No changes beyond the tolerances" in comp.to_text()
    rec = comp.to_record()
    assert rec["regressed"] is False and rec["changes"] == [] and rec["tolerances"]["drift_factor"] == 10
    json.dumps(rec, allow_nan=False)                # the pipeline writes it with allow_nan=False


def test_flipped_claim_verdict_regresses(base):
    comp = changed(base, lambda r: r["claims"][0].update(verdict="refuted"))
    assert comp.regressed
    assert statuses(comp) == {("claim", "energy is conserved", "verdict"): "regressed"}
    # a verdict that gets "better" is still a changed verdict
    comp = changed(base, lambda r: r["claims"][2].update(verdict="confirmed"))
    assert comp.regressed


def test_check_now_failing_regresses_and_now_passing_improves(base):
    comp = changed(base, lambda r: r["checks"][0].update(passed=False, measured=2e-9))
    assert comp.regressed
    assert statuses(comp)[("check", "energy_drift:coast", "passed")] == "regressed"
    failing = copy.deepcopy(base)
    failing["checks"][0].update(passed=False)
    comp = compare_results(failing, base)
    assert not comp.regressed
    assert statuses(comp)[("check", "energy_drift:coast", "passed")] == "improved"


def test_a_new_failing_check_regresses_a_new_passing_one_does_not(base):
    add = {"name": "constraint_drift:extra", "passed": False, "measured": 1e-3, "limit": 1e-9}
    assert changed(base, lambda r: r["checks"].append(dict(add))).regressed
    add["passed"] = True
    comp = changed(base, lambda r: r["checks"].append(dict(add)))
    assert not comp.regressed and statuses(comp) == {("check", "constraint_drift:extra", "passed"): "added"}


def test_moved_eigenvalue_regresses(base):
    def move(r):
        r["equilibria"]["straight_line"]["points"][45]["eigenvalues"][1][0] += 1e-4
    comp = changed(base, move)
    assert comp.regressed
    (c,) = comp.changes
    assert (c.area, c.item, c.quantity) == ("equilibrium", "straight_line", "eigenvalues")
    assert "1 of 61 points" in c.note and "v = 0.75" in c.note


def test_eigenvalue_noise_within_tolerance_is_not_a_change(base):
    def jiggle(r):
        for p in r["equilibria"]["straight_line"]["points"]:
            lam = p["eigenvalues"][1]
            lam[0] *= 1 + EIG_RTOL / 10
            p["eigenvalues"].reverse()                # order of the eigenvalues does not matter
        r["equilibria"]["rest"]["points"][0]["eigenvalues"][0][0] = 3e-9   # below the 1e-8 floor
    comp = changed(base, jiggle)
    assert not comp.regressed and comp.changes == []


def test_changed_stability_and_lost_points_regress(base):
    comp = changed(base, lambda r: r["equilibria"]["straight_line"]["points"][30].update(
        stability="unstable"))
    assert statuses(comp)[("equilibrium", "straight_line", "stability")] == "regressed"

    def lose(r):
        p = r["equilibria"]["straight_line"]["points"][10]
        p.clear()
        p.update(family=-1.0, status="no_solution", message="Newton did not converge")
    comp = changed(base, lose)
    assert comp.regressed and "no longer solved: v = -1" in comp.changes[0].note


def test_drift_figures_use_factor_and_floor(base):
    # better: not a regression, listed as improved (when the old figure was above round-off)
    base["simulations"]["reverse"]["energy_drift"] = 5e-11
    comp = changed(base, lambda r: r["simulations"]["reverse"].update(energy_drift=1e-15))
    assert not comp.regressed
    assert statuses(comp) == {("simulation", "reverse", "energy_drift"): "improved"}
    # better within round-off: not listed at all
    comp = changed(base, lambda r: r["simulations"]["coast"].update(energy_drift=1e-16))
    assert comp.changes == []
    base["simulations"]["reverse"]["energy_drift"] = 3.1e-13
    # worse, but by less than the factor: not even listed
    comp = changed(base, lambda r: r["simulations"]["reverse"].update(energy_drift=3.1e-13 * DRIFT_FACTOR * 0.9))
    assert comp.changes == []
    # worse by more than the factor but still round-off (below 1e-12): not a regression
    comp = changed(base, lambda r: r["simulations"]["coast"].update(constraint_drift=9e-13))
    assert not comp.regressed
    # worse by more than the factor and above the floor: a regression
    comp = changed(base, lambda r: r["simulations"]["coast"].update(energy_drift=2e-11))
    assert comp.regressed and "225× worse" in comp.changes[0].note


def test_solution_error_and_status_regress(base):
    assert changed(base, lambda r: r["solutions"]["tanh_speed"].update(max_error=1e-6)).regressed
    comp = changed(base, lambda r: r["solutions"]["tanh_speed"].update(symbolic_residual="a*m"))
    assert statuses(comp)[("solution", "tanh_speed", "symbolic_residual")] == "regressed"
    comp = changed(base, lambda r: r["simulations"]["coast"].update(status="failed", message="step size"))
    assert statuses(comp)[("simulation", "coast", "status")] == "regressed"
    comp = changed(base, lambda r: r["simulations"]["coast"].update(energy_drift=None))
    assert comp.regressed                                    # a figure that is no longer measured


def test_added_and_removed_items_are_listed_not_regressions(base):
    def edit(r):
        del r["claims"][5]
        r["simulations"]["extra"] = {"status": "ok", "energy_drift": 1e-13}
        del r["equilibria"]["rest"]
    comp = changed(base, edit)
    assert not comp.regressed
    assert set(statuses(comp).values()) == {"added", "removed"}


def test_text_table_names_every_regression(base):
    def edit(r):
        r["claims"][1]["verdict"] = "refuted"
        r["checks"][4]["passed"] = False
    text = changed(base, edit).to_text()
    assert "REGRESSED" in text and "(1.7.5) turning rate" in text and "formulation_agreement" in text
    assert text.splitlines()[-1].startswith("Result: REGRESSED (2 regressed")


def test_the_report_shows_the_changes(base, tmp_path):
    new = copy.deepcopy(base)
    new["claims"][1]["verdict"] = "refuted"
    new["comparison"] = compare_results(base, new, baseline_path="old/results.json").to_record()
    html = write_report(new, tmp_path, {"html"})["html"].read_text()
    section = html[html.index('<section id="comparison"'):html.index('<section id="provenance"')]
    assert "old/results.json" in section and "(1.7.5) turning rate" in section
    assert 'class="badge bad">regressed<' in section and 'class="row-bad"' in section
    assert "regression against the baseline" in html[:html.index('<section id="system"')]


# ------------------------------------------------------------------ the command line

def _write(tmp_path, name, data):
    p = tmp_path / name
    p.write_text(json.dumps(data), encoding="utf-8")
    return str(p)


@pytest.fixture()
def cli():
    from nhstudy.cli.commands import main
    return lambda *args: CliRunner().invoke(main, ["compare", *args])


def test_cli_identical_exits_0(cli, base, tmp_path):
    a = _write(tmp_path, "a.json", base)
    r = cli(a, a)
    assert r.exit_code == 0, r.output
    assert "not regressed" in r.output


def test_cli_flipped_verdict_exits_1(cli, base, tmp_path):
    new = copy.deepcopy(base)
    new["claims"][3]["verdict"] = "confirmed"
    r = cli(_write(tmp_path, "a.json", base), _write(tmp_path, "b.json", new))
    assert r.exit_code == 1, r.output
    assert "straight motion is stable for every v" in r.output and "REGRESSED" in r.output


def test_cli_accepts_report_folders_and_json_output(cli, base, tmp_path):
    (tmp_path / "old").mkdir()
    (tmp_path / "new").mkdir()
    _write(tmp_path / "old", "results.json", base)
    _write(tmp_path / "new", "results.json", base)
    r = CliRunner().invoke(__import__("nhstudy.cli.commands", fromlist=["main"]).main,
                           ["compare", "--json", str(tmp_path / "old"), str(tmp_path / "new")])
    assert r.exit_code == 0 and json.loads(r.output)["regressed"] is False


@pytest.mark.parametrize("content,expect", [
    (None, "no such file"),
    ("{not json", "not valid JSON"),
    ("[1, 2]", "expected an nhstudy results.json"),
    ('{"hello": 1}', "does not look like an nhstudy results.json"),
])
def test_cli_unreadable_input_exits_2_naming_the_file(cli, base, tmp_path, content, expect):
    good = _write(tmp_path, "good.json", base)
    bad = tmp_path / "bad.json"
    if content is not None:
        bad.write_text(content, encoding="utf-8")
    for args in ((str(bad), good), (good, str(bad))):
        r = cli(*args)
        assert r.exit_code == 2, r.output
        assert "bad.json" in r.output and expect in r.output


def test_branches_of_a_family_are_matched_separately(base):
    fam = base["equilibria"]["straight_line"]["points"]
    second = copy.deepcopy(fam[:5])
    for p in second:
        p["branch"] = 1
        p["eigenvalues"][1][0] += 0.5                   # the other branch has other eigenvalues
    base["equilibria"]["straight_line"]["points"] = fam + second
    assert compare_results(base, copy.deepcopy(base)).changes == []
    new = copy.deepcopy(base)
    new["equilibria"]["straight_line"]["points"][-1]["eigenvalues"][1][0] += 1e-3
    (c,) = compare_results(base, new).changes
    assert c.quantity == "eigenvalues" and "(branch 2)" in c.note



def test_the_report_renders_a_sparse_comparison_record(base, tmp_path):
    """A comparison record with only some keys (as another tool might write it) still renders."""
    base["comparison"] = {"regressed": True, "changes": [{"area": "claim", "item": "x", "status": "regressed"}]}
    html = write_report(base, tmp_path, {"html"})["html"].read_text()
    assert 'class="badge bad">regressed<' in html and "<span class=\"name\">x</span>" in html

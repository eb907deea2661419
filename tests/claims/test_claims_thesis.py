"""The whole thesis study (seed 002) through the pipeline: verdicts the tool must reach, each
against a hand derivation written next to it (slow: about a minute)."""
import json
import pathlib

import pytest
import sympy as sp

from nhstudy.input.expr import parse

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def claims(tmp_path_factory):
    run = pytest.importorskip("nhstudy.pipeline.run")
    out = tmp_path_factory.mktemp("disc")
    run.run_study(str(ROOT / "studies" / "pseudo_rigid_disc.yaml"), out_dir=out / "r", formats=["json"],
                        quiet=True)
    data = json.loads((out / "r" / "results.json").read_text())
    recs = {c["name"]: c for c in data.get("claims", [])}
    if not recs:
        pytest.skip("the study has no claims section in this checkout")
    return recs


def same(text, expected):
    return sp.simplify(parse(text) - parse(expected)) == 0


@pytest.mark.slow
def test_every_claim_has_a_verdict_and_evidence(claims):
    for c in claims.values():
        assert c["verdict"] in ("confirmed", "refuted", "undetermined")
        assert c["detail"] and c["source"]
        if c["verdict"] == "refuted" and c["kind"] != "stability":   # an equation: its difference
            assert c["difference"] is not None, c["name"]


@pytest.mark.slow
def test_thesis_brackets(claims):
    # x, e, f are not coupled to y = R rho in the metric: {x, x'} = -4/(5M) by (3.45) (see test_claims)
    assert claims["(3.71)"]["verdict"] == "confirmed"
    # the (g, h) block of the reduced metric is M R^2/4 I + M R^2 n n^T (n = (g, h)/rho, from y' = R n.(g', h')),
    # whose inverse is 4/(M R^2) (I - 4/5 n n^T): [g, g'] = -4/(M R^2) (1 - 4 g^2/(5 rho^2)) = {g, g'}
    # so (3.86) -4/(M R^2) is off by -16 g^2/(5 M R^2 rho^2), traced to (3.69)
    c = claims["(3.86)"]
    assert c["verdict"] == "refuted" and same(c["difference"], "-16*g**2/(5*M*R**2*(g**2 + h**2))")
    assert "the first refuted step is (3.69) [g, dot(g)]" in c["detail"]
    # (3.67): X_e = -4/(M R^2) d/de' (the thesis's own (3.50)) gives [e, e'] = -4/(M R^2), not -1/(M R^2)
    assert claims["(3.67) [e, dot(e)]"]["verdict"] == "refuted"
    assert same(claims["(3.67) [e, dot(e)]"]["difference"], "3/(M*R**2)")


@pytest.mark.slow
def test_thesis_equations(claims):
    # z' = {E, z} must give q' = u on D: x' = 4/5 x' + 1/5 x' with the dot restored in (3.90)
    c = claims["(3.90)"]
    assert c["verdict"] == "refuted" and c["typo"] and c["reading"]["verdict"] == "confirmed"
    assert c["reading"]["edit"].startswith("one symbol: f -> dot(f)")
    # g' = g' exactly, so (3.93) is off by 4 g sigma10/rho^2
    assert same(claims["(3.93)"]["difference"], "4*g*(g*dot(g) + h*dot(h))/(g**2 + h**2)")
    assert same(claims["(3.187)"]["difference"], "8*(g*dot(g) + h*dot(h))")
    assert claims["(3.192)"]["verdict"] == "confirmed"     # d/dt (e^2 + f^2) = 2 (e e' + f f')


@pytest.mark.slow
def test_thesis_rest_state_and_family(claims):
    # rest: g = 0, e^2 = 1/h, mu h^3 + G R h^2 = mu; with G = mu = R = 1: h^3 + h^2 = 1, h = 0.75488
    c = claims["rest state at rho8 = 0.3142"]
    assert c["verdict"] == "refuted" and float(c["difference"]) == pytest.approx(0.754878 - 0.3142, abs=1e-5)
    assert claims["rest state solves (3.207) and (3.213) with sigma17 = 0"]["verdict"] == "confirmed"
    # (3.199) = 0 at a fixed point gives sigma4 = -rho8 sigma17 / R, the opposite sign of (3.210)
    assert claims["(3.199) at the fixed points"]["verdict"] == "confirmed"
    assert claims["(3.210)"]["verdict"] == "refuted"


@pytest.mark.slow
def test_thesis_typos_are_counted_apart_from_errors(claims):
    # (3.50) X_e = -4/(M R^2) d/de' gives [e, e'] = -4/(M R^2): (3.67) prints -1, a one-number typo
    for n in ("(3.67) [e, dot(e)]", "(3.68) [f, dot(f)]"):
        assert claims[n]["verdict"] == "refuted" and claims[n]["typo"], n
        assert claims[n]["reading"]["edit"] == "one number: -1 -> -4 (in equals)"
    # (3.69): [g, g'] = -4/(M R^2) (1 - 4 g^2/(5 rho^2)): the same repair does not rescue it
    c = claims["(3.69) [g, dot(g)]"]
    assert c["verdict"] == "refuted" and not c["typo"] and c["readings"][0]["verdict"] == "refuted"
    for n in ("(3.84)", "(3.85)", "(3.91)", "(3.92)"):
        assert claims[n]["typo"] and claims[n]["reading"]["verdict"] == "confirmed", n
    from nhstudy.report.verdicts import claim_counts
    counts = claim_counts(claims.values())
    assert counts["typo"] == 7 and counts["unreadable"] == 3


@pytest.mark.slow
def test_thesis_garbled_prints_are_undetermined_and_their_readings_hold(claims):
    # x'', e'', f'' do not involve (3.86)-(3.87): (3.89) with the thesis's own brackets gives the
    # tool's accelerations, so the refutations of the printed (3.95)-(3.97) came from the extraction
    for n in ("(3.95)", "(3.96)", "(3.97)"):
        c = claims[n]
        assert c["verdict"] == "undetermined" and c["unreadable"] and c["reading"]["verdict"] == "confirmed", n
    # g'' does involve (3.86): the printed (3.98) stays refuted, traced there
    assert "the first refuted step is (3.86)" in claims["(3.98) as printed, fd read as fg"]["detail"]


@pytest.mark.slow
def test_thesis_sigma12_holds_on_the_branch_rolling_forward(claims):
    c = claims["(3.212) sigma12 >= 0"]
    assert c["verdict"] == "confirmed"
    assert [(b["branch"], b["verdict"]) for b in c["branches"]] == [("dot(x) > 0", "confirmed"),
                                                                    ("dot(x) <= 0", "refuted")]
    lo, hi = c["value_range"]
    assert 0.004 < lo < 0.006 and 0.76 < hi < 0.77

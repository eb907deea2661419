"""Seed 001 (the rolling disk of Example 1): (65)-(69) and (74)-(77), as the bundled study states them.

By hand, with the paper's H (60) = (p_theta^2 + B^2)/2, B = p_phi + p_x^2 cos(phi)/2 - p_y^2 sin(phi)/2,
and S (50): p = dS/dq gives p_theta = alpha1, p_x = alpha3, p_y = alpha4 and B = alpha2 (the
cos/sin terms of p_phi cancel), so q' = dH/dp is theta' = alpha1, phi' = B = alpha2 (65),
x' = B p_x cos(phi) = alpha2 alpha3 cos(phi), which is alpha1 cos(phi) = theta' cos(phi) (66), (67)
exactly when alpha3 = alpha1/alpha2, and y' = -B p_y sin(phi) = -alpha2 alpha4 sin(phi), which is
alpha1 sin(phi) (68), (69) when alpha4 = -alpha1/alpha2. The momentum equations (70)-(73) from (60)
are p' = -dH/dq + lambda df/dq': H does not depend on theta, x, y, so (74), (76), (77) follow, but
dH/dphi = B (-p_x^2 sin(phi) - p_y^2 cos(phi))/2 is not 0, so (75) p_phi' = 0 does not. With the
system's own H = |p|^2/2 (unit mass, inertias, radius) all four hold."""
from __future__ import annotations

import pytest
import sympy as sp

from nhstudy.claims import check_model
from nhstudy.core.errors import load_yaml
from nhstudy.input.expr import parse
from nhstudy.input.model import load_system, resolve_system
from nhstudy.study.load import resolve_study


@pytest.fixture(scope="module")
def disk():
    doc = load_yaml(resolve_study("rolling_disk"))
    model = load_system(resolve_system("rolling_disk")).with_parameters(doc.data["parameters"])
    by_name = {c["name"]: c for c in doc.data["claims"]}
    return model, by_name


def _check(disk, *names, **changes):
    model, by_name = disk
    claims = [{**by_name[n], **changes} for n in names]
    return {r["name"]: r for r in check_model(model, claims)}


def test_65_to_69_hold_on_the_flow_of_60_at_the_momenta_of_50(disk):
    names = ["(65) phi' = alpha_2 on the flow of (60)", "(66) x' = alpha_1 cos(phi) on the flow of (60)",
             "(67) x' = theta' cos(phi) on the flow of (60)", "(68) y' = alpha_1 sin(phi) on the flow of (60)",
             "(69) y' = theta' sin(phi) on the flow of (60)"]
    recs = _check(disk, *names)
    assert [recs[n]["verdict"] for n in names] == ["confirmed"] * 5
    detail = recs[names[1]]["detail"]
    assert "dot(x) = alpha1*cos(phi)" in detail and "alpha3 = alpha1/alpha2" in detail


def test_66_needs_the_papers_alpha3(disk):
    # without alpha3 = alpha1/alpha2 the flow gives x' = alpha2 alpha3 cos(phi)
    rec = _check(disk, "(66) x' = alpha_1 cos(phi) on the flow of (60)", relations={})
    (r,) = rec.values()
    assert r["verdict"] == "refuted"
    assert sp.simplify(parse(r["difference"]) - parse("alpha1*cos(phi) - alpha2*alpha3*cos(phi)")) == 0


def test_74_to_77_are_true_but_do_not_follow_from_60(disk):
    recs = _check(disk, "(74)-(77) momentum equations", "(74)-(77) from (60) by (70)-(73)")
    assert recs["(74)-(77) momentum equations"]["verdict"] == "confirmed"      # the system's own H
    r = recs["(74)-(77) from (60) by (70)-(73)"]
    assert r["verdict"] == "refuted" and r["with_system_hamiltonian"] == "confirmed"
    assert list(r["difference"]) == ["dot(p_phi)"]                             # (75) only
    B = parse("p_phi + p_x**2*cos(phi)/2 - p_y**2*sin(phi)/2")
    dH_dphi = B * parse("(-p_x**2*sin(phi) - p_y**2*cos(phi))/2")
    # claimed - derived = 0 - (-dH/dphi)
    assert sp.simplify(parse(r["difference"]["dot(p_phi)"]) - dH_dphi) == 0
    assert "with the system's own H the claim is confirmed" in r["detail"]


def test_the_knife_edge_step_is_the_same(disk):
    """Example 2: (120) = B^2/2 with B = p_phi + (p_x^2 cos(phi) - p_y^2 sin(phi))/2 and S (112): B =
    alpha1 at p = dS/dq, so phi' = alpha1 (124), x' = alpha1 alpha2 cos(phi) = cos(phi) when alpha2 =
    1/alpha1 (125), y' = -alpha1 alpha3 sin(phi) = sin(phi) when alpha3 = -1/alpha1 (126); dH/dphi is
    not 0, so (130) p_phi' = 0 does not follow from (120) (it holds with the system's own H)."""
    doc = load_yaml(resolve_study("knife_edge"))
    model = load_system(resolve_system("knife_edge")).with_parameters(doc.data["parameters"])
    by_name = {c["name"]: c for c in doc.data["claims"]}
    names = ["(124) phi' = alpha_1 on the flow of (120)", "(125) x' = cos(phi) on the flow of (120)",
             "(126) y' = sin(phi) on the flow of (120)", "(130)-(132) from (120) by (127)-(129)"]
    recs = {r["name"]: r for r in check_model(model, [by_name[n] for n in names])}
    assert [recs[n]["verdict"] for n in names] == ["confirmed"] * 3 + ["refuted"]
    r = recs[names[3]]
    assert list(r["difference"]) == ["dot(p_phi)"] and r["with_system_hamiltonian"] == "confirmed"
    B = parse("p_phi + (p_x**2*cos(phi) - p_y**2*sin(phi))/2")
    assert sp.simplify(parse(r["difference"]["dot(p_phi)"]) - sp.diff(B**2 / 2, parse("phi"))) == 0

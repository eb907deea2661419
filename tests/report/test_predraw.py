"""The PDF's formulas drawn while the run computes (nhstudy.report.predraw): what a record asks for is
drawn into the disk cache, so that the PDF finds it there instead of drawing it; the process ends
when it is stopped; claims hand each record over as soon as it is decided."""
from __future__ import annotations

import time

import pytest

from nhstudy.report.pdf import _ziamath, pdf_available

pytestmark = pytest.mark.skipif(pdf_available() is not None or _ziamath() is None,
                                reason="the PDF extra (WeasyPrint, ziamath) is not installed")

# a claim record as results.json has it, with a difference long enough to be broken into lines
CLAIM = {"name": "long", "kind": "bracket", "verdict": "refuted", "measured": 1.0, "detail": "", "source": "",
         "difference": " + ".join(f"{i + 2}*g**{i + 2}/(h + {i + 1})" for i in range(30)), "must_hold": False,
         "method": "symbolic", "tol": 1e-08, "tool": "g", "typo": False, "failed": False}


def _long(keys):
    return next(k for k in keys if len(k[0]) > 600 and k[1])       # the difference, a display formula


@pytest.fixture
def cache(tmp_path, monkeypatch):
    monkeypatch.setenv("NHSTUDY_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv("NHSTUDY_NO_CACHE", raising=False)
    monkeypatch.delenv("NHSTUDY_PREDRAW", raising=False)
    import nhstudy.report.predraw as D
    monkeypatch.setattr(D, "core_to_spare", lambda: True)     # whatever else the machine runs now
    import nhstudy.report.pdf as P
    P._svg.cache_clear()
    yield tmp_path / "cache"
    P._svg.cache_clear()


def _from_cache_only(monkeypatch):
    """From here on a formula not in the disk cache cannot be drawn (ziamath raises)."""
    import nhstudy.report.pdf as P
    P._svg.cache_clear()

    def refuse(latex, display):
        raise AssertionError(f"drawn again: {latex[:40]}")
    monkeypatch.setattr(P, "_draw_svg", refuse)


def test_a_records_formulas_are_drawn_into_the_cache_the_pdf_reads(tmp_path, cache, monkeypatch):
    import nhstudy.report.pdf as P
    from nhstudy.report.predraw import draw_record
    keys = draw_record({"claims": [CLAIM]}, tmp_path)
    long = _long(keys)                                       # the difference the claim's report shows
    before = {k: P.formula_layout(*k) for k in keys}
    _from_cache_only(monkeypatch)
    after = {k: P.formula_layout(*k) for k in keys}         # every line from the cache, none drawn
    assert after == before and len(after[long]) > 1
    _, wanted = P._first_pass({"claims": [CLAIM]}, tmp_path)
    assert set(wanted) == set(keys)                          # what the report of it asks for
    assert draw_record({"claims": [CLAIM]}, tmp_path, set(keys)) == []     # nothing twice


def test_the_process_draws_what_it_is_handed_and_ends_when_stopped(tmp_path, cache, monkeypatch):
    import nhstudy.report.pdf as P
    from nhstudy.report.predraw import start_predrawing
    from nhstudy.report.predraw import draw_record
    predraw = start_predrawing(tmp_path)
    assert predraw is not None
    process = predraw._process
    predraw.add({"claims": [CLAIM]})
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")             # the keys, found here without drawing into the cache
    monkeypatch.setattr(P, "formula_layout", lambda *k: None)
    long = _long(draw_record({"claims": [CLAIM]}, tmp_path))
    monkeypatch.undo()
    monkeypatch.setenv("NHSTUDY_CACHE", str(cache))
    _from_cache_only(monkeypatch)
    deadline = time.monotonic() + 120               # waits for the other process; asserts no duration
    while True:
        try:
            layout = P.formula_layout(*long)
            break
        except AssertionError:
            assert time.monotonic() < deadline, "the predrawing process drew nothing"
            time.sleep(0.2)
    assert layout and len(layout) > 1
    predraw.stop()
    assert not process.is_alive()
    predraw.stop()                                   # idempotent
    predraw.add({"claims": [CLAIM]})                 # after stop: ignored


def test_no_process_without_the_cache_or_when_switched_off(tmp_path, cache, monkeypatch):
    import nhstudy.report.predraw as D
    from nhstudy.report.predraw import start_predrawing
    monkeypatch.setattr(D, "core_to_spare", lambda: False)    # a busy machine
    assert start_predrawing(tmp_path) is None
    monkeypatch.setattr(D, "core_to_spare", lambda: True)
    monkeypatch.setenv("NHSTUDY_PREDRAW", "0")
    assert start_predrawing(tmp_path) is None
    monkeypatch.delenv("NHSTUDY_PREDRAW")
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")
    assert start_predrawing(tmp_path) is None


def test_claims_hand_over_each_record_as_it_is_decided(monkeypatch):
    # check_claims calls on_record with each record, in order, before it goes on to the next claim
    import nhstudy.claims as C
    seen = []
    monkeypatch.setattr(C, "_check_one", lambda entry, env: {
        "record": {"name": entry[0]["name"], "verdict": "confirmed", "detail": f"after {len(seen)} handed"},
        "timed_out": False})
    parsed = [({"name": f"c{i}"}, None, i, {}) for i in range(3)]
    records = C.check_claims(parsed, None, on_record=seen.append)
    assert [r["name"] for r in seen] == ["c0", "c1", "c2"] and seen == records
    assert [r["detail"] for r in records] == ["after 0 handed", "after 1 handed", "after 2 handed"]


def test_a_core_to_spare_is_two_cores_and_a_load_below_the_cores_less_a_half(monkeypatch):
    import nhstudy.report.predraw as D
    for cores, load, spare in ((2, 1.4, True), (2, 1.5, False), (1, 0.0, False), (8, 7.4, True), (8, 7.6, False)):
        monkeypatch.setattr(D.os, "cpu_count", lambda: cores)
        monkeypatch.setattr(D.os, "getloadavg", lambda: (load, 0.0, 0.0))
        assert D.core_to_spare() is spare, (cores, load)

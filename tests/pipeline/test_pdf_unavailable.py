"""`--format pdf` asked for where the PDF cannot be made: exit 2 with the install hint, before any
work. A study whose own report.formats lists pdf still runs, writes its HTML and says what to install."""
from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

import nhstudy.report.pdf as pdf
from nhstudy.cli.commands import main

from test_run import TINY

MISSING = "WeasyPrint is not available (ImportError: no module named weasyprint); " + pdf.INSTALL_HINT


@pytest.fixture
def no_weasyprint(monkeypatch):
    monkeypatch.setattr(pdf, "pdf_available", lambda: MISSING)


@pytest.fixture
def tiny_study(tmp_path, root):
    def write(formats):
        path = tmp_path / "tiny.yaml"
        path.write_text(TINY.format(root=root).replace("formats: [json]", f"formats: [{formats}]"))
        return path
    return write


def test_run_asked_for_pdf_is_exit_2_before_any_work(no_weasyprint, tiny_study, tmp_path, monkeypatch):
    from nhstudy.study import load as study
    monkeypatch.setattr(study, "load_study", lambda *a, **k: pytest.fail("nothing is loaded or run"))
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["run", str(tiny_study("json")), "--out", str(out), "--format", "html,pdf"])
    assert result.exit_code == 2, result.output
    assert "--format" in result.output and "install nhstudy[pdf]" in result.output
    assert "nothing was run" in result.output
    assert not out.exists()


def test_run_without_pdf_asked_is_not_affected(no_weasyprint, tiny_study, tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["run", str(tiny_study("json")), "--out", str(out), "--format", "json",
                                       "--quiet"])
    assert result.exit_code == 0, result.output
    assert (out / "results.json").is_file()


def test_a_study_that_lists_pdf_still_writes_its_html_and_says_what_to_install(no_weasyprint, tiny_study, tmp_path):
    out = tmp_path / "out"
    result = CliRunner().invoke(main, ["run", str(tiny_study("html, pdf, json")), "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "report.html").is_file() and not (out / "report.pdf").exists()
    assert "PDF not written" in result.output and "install nhstudy[pdf]" in result.output


@pytest.fixture
def results_dir(tmp_path):
    from nhstudy.report.example import sleigh_records
    out = tmp_path / "rep"
    out.mkdir()
    (out / "results.json").write_text(json.dumps(sleigh_records(out)))
    return out


def test_report_asked_for_pdf_is_exit_2_and_renders_nothing(no_weasyprint, results_dir, monkeypatch):
    import nhstudy.report as report
    monkeypatch.setattr(report, "write_report", lambda *a, **k: pytest.fail("nothing is rendered"))
    result = CliRunner().invoke(main, ["report", str(results_dir), "--format", "html,pdf"])
    assert result.exit_code == 2, result.output
    assert "--format pdf" in result.output and "install nhstudy[pdf]" in result.output
    assert not (results_dir / "report.html").exists()


def test_report_by_default_keeps_the_html_and_says_what_to_install(no_weasyprint, results_dir):
    result = CliRunner().invoke(main, ["report", str(results_dir)])
    assert (results_dir / "report.html").is_file() and not (results_dir / "report.pdf").exists()
    assert "PDF not written" in result.output and "install nhstudy[pdf]" in result.output
    assert result.exit_code == 2                 # as before: the default asks for a PDF it did not get

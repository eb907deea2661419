"""Replay every input that ever crashed nhstudy (tests/fuzz_corpus/), with the outcome it must have
now: the exit status and the words of the message (tests/fuzz_corpus/expected.yaml)."""
from __future__ import annotations

import os
from pathlib import Path

import pytest
import yaml

from fuzz_support import CORPUS, invoke

EXPECTED = yaml.safe_load((CORPUS / "expected.yaml").read_text(encoding="utf-8"))


def test_every_corpus_file_has_an_expected_outcome():
    files = {str(p.relative_to(CORPUS)) for p in CORPUS.rglob("*.yaml")
             if p.name != "expected.yaml" and "found" not in p.relative_to(CORPUS).parts}
    listed = {k for k, v in EXPECTED.items() if "generate" not in v}
    assert files == listed, f"not listed: {sorted(files - listed)}; listed but missing: {sorted(listed - files)}"


def _out(tmp_path, kind):
    if kind == "dangling_symlink":
        out = tmp_path / "link"
        out.symlink_to(tmp_path / "nowhere")
    elif kind == "regular_file":
        out = tmp_path / "a-file"
        out.write_text("not a report\n")
    elif kind == "unwritable_parent":
        blocker = tmp_path / "blocker"
        blocker.write_text("a file where a folder should be\n")
        out = blocker / "reports" / "out"
    elif kind == "dot":                       # --out . : the corpus folder itself, which holds the study
        out = Path(".")
    elif kind == "proc":
        out = Path("/proc/x")
    else:
        out = tmp_path / "out"
    return out


def _generated(tmp_path, kind):
    if kind == "sparse_5gb":
        f = tmp_path / "huge.yaml"
        with open(f, "wb") as fh:
            fh.truncate(5 * 1024 ** 3)         # sparse: no disk is used, and nothing may read it all
        return f
    if kind == "symlink_to_outside":         # a submission that is a link to a file outside its folder
        (tmp_path / "outside").mkdir()
        secret = tmp_path / "outside" / "secret.yaml"
        secret.write_text("SECRET_line: [not, yaml\n")
        (tmp_path / "submission").mkdir()
        f = tmp_path / "submission" / "submission.yaml"
        f.symlink_to(secret)
        return f
    raise AssertionError(kind)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_corpus_input_has_its_outcome(name, tmp_path):
    spec = EXPECTED[name]
    f = _generated(tmp_path, spec["generate"]) if "generate" in spec else CORPUS / name
    limit = str(spec.get("time_limit", 20))
    if spec["command"] == "run":
        out = _out(tmp_path, spec.get("out"))
        args = ["run", "--time-limit", limit, "--format", "json", "--quiet", "--out", out, f]
    elif spec["command"] == "grade":          # the file is the submission; `assignment:` a bundled name or file
        args = ["grade", spec["assignment"], f, "--out", tmp_path / "grades", "--format", "html,json,gradescope",
                "--quiet", "--workers", "1"]
    else:
        args = [spec["command"], "--time-limit", limit, f]
    cwd = os.getcwd()
    try:
        os.chdir(f.parent)                    # studies name their systems relative to themselves
        result = invoke(*args)
    finally:
        os.chdir(cwd)
    text = result.output
    assert result.exit_code == spec["exit"], text[-3000:]
    assert "Traceback" not in text and "internal error" not in text
    for words in spec["says"]:
        assert words in text, f"{words!r} not in:\n{text[-3000:]}"
    if spec.get("out") == "dangling_symlink":           # left as it was: not followed, not moved aside
        assert (tmp_path / "link").is_symlink() and os.readlink(tmp_path / "link") == str(tmp_path / "nowhere")
    if spec.get("out") == "regular_file":
        assert (tmp_path / "a-file").read_text() == "not a report\n"
    if spec["command"] == "run":
        assert not [p.name for p in tmp_path.iterdir() if p.name.startswith(".")]   # no staging, old or lock left

"""The output folder is nhstudy's only when nhstudy wrote it (issues 20 and 27): `--out .` beside
the study, a folder above the study or its system, a folder of the user's that happens to hold a
results.json, a report the user added a file to: each refused before anything runs, every file left
byte for byte. Faults of the disk or the folder (a mount point, a full disk, /proc) are exit 2 with
what to do, never "a bug", and a report already computed is kept whole where it can be."""
from __future__ import annotations

import errno
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

import nhstudy.pipeline.outdir as outdir
import nhstudy.pipeline.run
from nhstudy.cli.commands import main
from nhstudy.pipeline.outdir import MANIFEST

ROOT = Path(__file__).resolve().parents[2]
SYSTEM = (ROOT / "tests" / "fuzz_corpus" / "systems" / "tiny.yaml").read_text()
STUDY = """\
title: tiny
system: {system}
formulations: [lagrange_dalembert]
simulations:
  - name: s
    initial: {{x: 1, y: 0, dot(x): 0, dot(y): 1}}
    t_end: 1
    samples: 20
report: {{formats: [json]}}
"""


def project(folder: Path, system="system.yaml", system_dir=None) -> Path:
    """study.yaml in ``folder`` with its system (in ``system_dir``, default the same folder)."""
    folder.mkdir(parents=True, exist_ok=True)
    (system_dir or folder).mkdir(parents=True, exist_ok=True)
    ((system_dir or folder) / Path(system).name).write_text(SYSTEM)
    (folder / "study.yaml").write_text(STUDY.format(system=system))
    return folder / "study.yaml"


def run(study, out, *extra):
    return CliRunner().invoke(main, ["run", "--quiet", "--format", "json", "--out", str(out), *extra, str(study)],
                              catch_exceptions=False)


def snapshot(folder: Path) -> dict:
    """Every file under ``folder`` (dot-files too) with its bytes, and every folder."""
    return {p.relative_to(folder).as_posix(): (p.read_bytes() if p.is_file() else None)
            for p in sorted(folder.rglob("*"))}


def dot_entries(folder: Path) -> list:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


# -- 1. only what nhstudy wrote is replaced ------------------------------------------------------
def test_out_dot_beside_the_study_is_refused_and_every_file_is_left(tmp_path, monkeypatch):
    study = project(tmp_path / "work")
    (tmp_path / "work" / "notes.txt").write_text("my notes\n")
    (tmp_path / "work" / "results.json").write_text('{"mine": true}\n')
    before = snapshot(tmp_path / "work")
    monkeypatch.chdir(tmp_path / "work")
    result = run("study.yaml", ".")
    assert result.exit_code == 2, result.output
    assert f"--out {tmp_path / 'work'}: holds 'study.yaml', which this run reads" in result.output
    assert "1 problem found; nothing was run." in result.output
    assert snapshot(tmp_path / "work") == before                 # study, system, notes, results.json
    assert sorted(p.name for p in tmp_path.iterdir()) == ["work"]  # no staging, lock or probe left


def test_out_above_the_study_or_its_system_is_refused(tmp_path, monkeypatch):
    study = project(tmp_path / "proj" / "studies", system="../systems/tiny.yaml",
                    system_dir=tmp_path / "proj" / "systems")
    before = snapshot(tmp_path)
    result = run(study, tmp_path / "proj")
    assert result.exit_code == 2 and "which this run reads" in result.output and "study.yaml" in result.output
    monkeypatch.chdir(tmp_path / "proj" / "studies")
    result = run("study.yaml", "../systems")                     # the system's folder, not the study's
    assert result.exit_code == 2, result.output
    assert "holds '" in result.output and "tiny.yaml', which this run reads" in result.output
    assert snapshot(tmp_path) == before


def test_a_folder_of_the_users_with_a_results_json_is_not_a_report(tmp_path):
    study = project(tmp_path / "work")
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "results.json").write_text('{"mine": true}\n')
    (mine / "notes.txt").write_text("my notes\n")
    (mine / "drafts").mkdir()
    before = snapshot(mine)
    result = run(study, mine)
    assert result.exit_code == 2, result.output
    assert "is a non-empty directory that is not an nhstudy report (it holds drafts/, notes.txt, which nhstudy " \
           "did not write)" in result.output
    assert snapshot(mine) == before


def test_a_report_carries_the_list_of_its_files_and_is_replaced(tmp_path):
    study = project(tmp_path / "work")
    out = tmp_path / "out"
    assert run(study, out).exit_code == 0
    marker = json.loads((out / MANIFEST).read_text(encoding="utf-8"))
    files = sorted(k for k, v in snapshot(out).items() if v is not None and k != MANIFEST)
    assert marker["files"] == files == ["results.json", "simulations/s.csv"]
    (out / "report.html").write_text("<p>drawn by `nhstudy report`</p>\n")   # a report's file, not listed
    assert run(study, out).exit_code == 0                          # replaced
    assert not (out / "report.html").exists() and (out / MANIFEST).is_file()
    assert dot_entries(tmp_path) == []


def test_a_report_the_user_added_a_file_to_is_not_replaced(tmp_path):
    study = project(tmp_path / "work")
    out = tmp_path / "out"
    assert run(study, out).exit_code == 0
    (out / "notes.txt").write_text("my notes\n")
    (out / "figures").mkdir()
    (out / "figures" / "sketch.jpg").write_bytes(b"\xff\xd8 a photo")
    before = snapshot(out)
    result = run(study, out)
    assert result.exit_code == 2, result.output
    assert "is an nhstudy report that also holds files nhstudy did not write (figures/sketch.jpg, notes.txt)" \
        in result.output and "nothing was run" in result.output
    assert snapshot(out) == before


def test_an_older_report_without_the_marker_is_replaced_only_if_it_is_all_report(tmp_path):
    study = project(tmp_path / "work")
    old = tmp_path / "old"
    (old / "simulations").mkdir(parents=True)
    (old / "figures").mkdir()
    (old / "results.json").write_text('{"schema": 1}\n')
    (old / "report.html").write_text("<p>old</p>\n")
    (old / "simulations" / "s.csv").write_text("t,x\n")
    (old / "figures" / "s_energy.svg").write_text("<svg/>\n")
    assert run(study, old).exit_code == 0
    assert (old / MANIFEST).is_file() and not (old / "report.html").exists()
    assert json.loads((old / "results.json").read_text())["study"]["title"] == "tiny"   # the new one
    older = tmp_path / "older"
    (older / "figures").mkdir(parents=True)
    (older / "results.json").write_text('{"schema": 1}\n')
    (older / "figures" / "s_energy.svg").write_text("<svg/>\n")
    (older / "thesis.tex").write_text("years of work\n")
    before = snapshot(older)
    result = run(study, older)
    assert result.exit_code == 2 and "not an nhstudy report (it holds thesis.tex" in result.output
    assert snapshot(older) == before


def test_a_file_added_while_the_run_goes_stops_the_swap_and_the_report_is_kept(tmp_path, monkeypatch):
    study = project(tmp_path / "work")
    out = tmp_path / "out"
    assert run(study, out).exit_code == 0
    real = outdir.staging_dir

    def and_a_note(out_dir):
        staging = real(out_dir)
        (Path(out_dir) / "notes.txt").write_text("written during the run\n")
        return staging

    monkeypatch.setattr(nhstudy.pipeline.run, "staging_dir", and_a_note)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")                   # computed, not replayed
    before_run = snapshot(out)
    result = run(study, out)
    assert result.exit_code == 2, result.output
    assert "changed while the run was going: it now is an nhstudy report that also holds files nhstudy did not " \
           "write (notes.txt)" in result.output
    assert f"kept whole in '{tmp_path / 'out.new'}'" in result.output
    assert "the run finished but its report is not at --out" in result.output
    after = snapshot(out)
    assert after.pop("notes.txt") == b"written during the run\n" and after == before_run
    assert sorted(snapshot(tmp_path / "out.new")) == [MANIFEST, "results.json", "simulations", "simulations/s.csv"]
    assert dot_entries(tmp_path) == []


# -- 2. faults of the disk or the folder: exit 2, what to do, the report kept --------------------
def _failing_rename(monkeypatch, path: Path, code: int, side="src"):
    real = os.rename

    def rename(src, dst):                 # dst: only the new report's move (the old one may go back)
        if Path(src) == path if side == "src" else Path(dst) == path and ".staging-" in Path(src).name:
            raise OSError(code, os.strerror(code), str(src), None, str(dst))
        return real(src, dst)

    monkeypatch.setattr(os, "rename", rename)


@pytest.mark.parametrize("code, side, advice", [
    (errno.EBUSY, "src", "it is a mount point or in use, and a report is put in place by a rename: give a folder "
                         "inside it as --out"),
    (errno.EXDEV, "dst", "it is on another file system than its parent (a mount point)"),
    (errno.ENOSPC, "dst", "the disk is full: free space (or give --out on another disk) and run again"),
])
def test_a_rename_that_fails_keeps_both_reports(tmp_path, monkeypatch, code, side, advice):
    study = project(tmp_path / "work")
    out = tmp_path / "out"
    assert run(study, out, "--format", "json").exit_code == 0
    before = snapshot(out)
    _failing_rename(monkeypatch, out, code, side)    # src: moving the old report aside; dst: moving the new one in
    result = run(study, out)
    assert result.exit_code == 2, result.output
    assert "internal error" not in result.output and "this is a bug" not in result.output
    assert f"--out {out}: cannot be replaced ({os.strerror(code)}): {advice}" in result.output
    assert f"Nothing in it was changed; the new report is kept whole in '{tmp_path / 'out.new'}'" in result.output
    assert snapshot(out) == before                                    # the earlier report, byte for byte
    kept = snapshot(tmp_path / "out.new")
    assert json.loads(kept["results.json"])["study"]["title"] == "tiny" and MANIFEST in kept
    assert dot_entries(tmp_path) == []                                # no staging, old folder or lock left
    monkeypatch.undo()
    assert run(study, out).exit_code == 0                             # and the next run is not in the way
    assert (tmp_path / "out.new").is_dir() and not (tmp_path / "out.new-2").exists()


def test_a_full_disk_while_writing_is_exit_2_and_the_earlier_report_stays(tmp_path, monkeypatch):
    study = project(tmp_path / "work")
    out = tmp_path / "out"
    assert run(study, out).exit_code == 0
    before = snapshot(out)

    def full(path, *a, **k):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(path))

    monkeypatch.setattr(nhstudy.pipeline.run, "_write_csv", full)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")
    result = run(study, out)
    assert result.exit_code == 2, result.output
    assert "writing '" in result.output and "s.csv' failed (No space left on device): the disk is full: free " \
                                            "space (or give --out on another disk) and run again" in result.output
    assert "the run stopped before its report was complete; nothing at --out was changed." in result.output
    assert snapshot(out) == before and dot_entries(tmp_path) == []


def test_no_room_for_the_staging_folder_is_exit_2(tmp_path, monkeypatch):
    study = project(tmp_path / "work")
    real = outdir.tempfile.mkdtemp

    def mkdtemp(prefix="", dir=None):
        if ".staging-" in prefix:
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(dir))
        return real(prefix=prefix, dir=dir)

    monkeypatch.setattr(outdir.tempfile, "mkdtemp", mkdtemp)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")
    result = run(study, tmp_path / "out")
    assert result.exit_code == 2, result.output
    assert f"--out {tmp_path / 'out'}: no staging folder can be made beside it (No space left on device): the " \
           f"disk is full" in result.output and "nothing was written; nothing at --out was changed." in result.output
    assert not (tmp_path / "out").exists() and dot_entries(tmp_path) == []


def test_another_os_error_while_writing_is_still_a_bug(tmp_path, monkeypatch):
    study = project(tmp_path / "work")

    def broken(path, *a, **k):
        raise OSError(errno.EINVAL, os.strerror(errno.EINVAL), str(path))

    monkeypatch.setattr(nhstudy.pipeline.run, "_write_csv", broken)
    monkeypatch.setenv("NHSTUDY_NO_CACHE", "1")
    result = run(study, tmp_path / "out")
    assert result.exit_code == 3 and "internal error: OSError" in result.output
    assert not (tmp_path / "out").exists() and dot_entries(tmp_path) == []


@pytest.mark.skipif(not Path("/proc/self").is_dir(), reason="no /proc here")
def test_out_in_proc_is_refused_before_anything_runs(tmp_path):
    study = project(tmp_path / "work")
    result = run(study, "/proc/x")
    assert result.exit_code == 2, result.output
    assert "--out /proc/x: " in result.output and "its parent '/proc'" in result.output   # not writable / no folder
    assert "nothing was run" in result.output and "internal error" not in result.output


def test_a_mount_point_is_refused_before_anything_runs(tmp_path, monkeypatch):
    study = project(tmp_path / "work")
    vol = tmp_path / "vol"
    vol.mkdir()
    (vol / "data.bin").write_bytes(b"the volume's own data")
    monkeypatch.setattr(outdir, "_mount_points", lambda: {os.path.realpath(vol)})
    result = run(study, vol)
    assert result.exit_code == 2, result.output
    assert f"--out {vol}: is a mount point" in result.output and f"give a folder inside it, such as --out " \
                                                                  f"{vol / 'report'}" in result.output
    assert snapshot(vol) == {"data.bin": b"the volume's own data"} and dot_entries(tmp_path) == []


def test_mountinfo_names_the_mount_points_with_their_spaces(tmp_path, monkeypatch):
    info = tmp_path / "mountinfo"
    info.write_text("22 1 8:1 / / rw - ext4 /dev/vda rw\n"
                    "40 22 8:1 /src /data/my\\040volume rw - ext4 /dev/vda rw\n")
    real = Path.read_text
    monkeypatch.setattr(Path, "read_text", lambda self, *a, **k: real(info if str(self) == "/proc/self/mountinfo"
                                                                       else self, *a, **k))
    assert outdir._mount_points() == {"/", "/data/my volume"}


_REAL = r"""
set -e
mount -t tmpfs -o size=4m none "$W/vol"
mount --bind "$W/src" "$W/bound"
cd "$W/work"
set +e
nhstudy run study.yaml --quiet --format json --out "$W/bound"; echo "rc=$?"
nhstudy run study.yaml --quiet --format json --out "$W/vol/r"; echo "rc=$?"
md5sum "$W/vol/r/results.json"
dd if=/dev/zero of="$W/vol/filler" bs=4k 2>/dev/null
NHSTUDY_NO_CACHE=1 nhstudy run study.yaml --quiet --format json --out "$W/vol/r"; echo "rc=$?"
md5sum "$W/vol/r/results.json"
ls -A "$W/vol"
"""


@pytest.mark.slow                                            # about 12 s: three runs in their own processes
@pytest.mark.skipif(os.geteuid() != 0 or not shutil.which("unshare") or not shutil.which("nhstudy"),
                    reason="needs root and unshare to mount in a private mount namespace")
def test_a_real_bind_mount_and_a_real_full_disk(tmp_path):
    """The same faults for real, in a mount namespace of its own (gone with the process)."""
    project(tmp_path / "work")
    (tmp_path / "vol").mkdir()
    (tmp_path / "bound").mkdir()
    (tmp_path / "src").mkdir()                  # a bind mount of the same file system: os.path.ismount says no
    env = {**os.environ, "W": str(tmp_path), "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}"}
    done = subprocess.run(["unshare", "-m", "--propagation", "private", "sh", "-c", _REAL], env=env,
                          capture_output=True, text=True, timeout=120)
    if "mount:" in done.stderr and "rc=" not in done.stdout:
        pytest.skip(f"cannot mount here: {done.stderr.strip()}")
    rcs = [line for line in done.stdout.splitlines() if line.startswith("rc=")]
    sums = [line.split()[0] for line in done.stdout.splitlines() if "results.json" in line]
    assert rcs == ["rc=2", "rc=0", "rc=2"], done.stdout + done.stderr
    assert f"--out {tmp_path / 'bound'}: is a mount point" in done.stderr
    assert "No space left on device): the disk is full" in done.stderr and "internal error" not in done.stderr
    assert sums[0] == sums[1]                                 # the earlier report, byte for byte
    assert done.stdout.rstrip().endswith("filler\nr")           # no staging, old folder or lock left

"""An unchanged run replayed: the same command on the same files gives the stored output folder.

Every stage result of ``nhstudy run`` is cached under a key of its own inputs (nhstudy.cache.stages),
so a re-run of an unchanged study does no symbolic or numeric work; but it still imports sympy,
scipy and numpy and reads and validates the study (about 2 s of the disc's 2.5 s). This is the
level above: the whole output folder (results.json, the reports, figures, equations, CSV files),
stored under a key of everything the run reads:

* the bytes of the study file and of its system file (sha256), of the baseline when given;
* the study as named, the working folder (paths in the report are relative to it), the formats;
* the stage time limit, the backend (NHSTUDY_BACKEND), nhstudy's version, a fingerprint of the
  whole package and of the report templates, and the versions of the libraries that compute.

A run is stored only when every stage result of it was stored (none depends on the machine: no
time limit was reached), it has no sweeps (their points have wall-time limits and checkpoints),
and no section failed. On a hit nothing is imported beyond this module, the YAML reader and click:
the files are written into a staging folder and swapped in as a run's are, and results.json gets
this run's provenance (command, start, timings, ``reused: {"run": ...}``) with the computing run's
under ``provenance.replayed``. The reports themselves are the computing run's, byte for byte.

Entries are JSON (nhstudy.cache.store: atomic, digest-checked, least recently used evicted); a
stored file name is accepted only inside the report's own folders, so an entry cannot write
anywhere else. ``NHSTUDY_NO_CACHE=1`` turns replay off with the rest of the cache;
``NHSTUDY_REPLAY=0`` turns off only the replay (every stage is then looked up on its own).
"""
from __future__ import annotations

import base64
import hashlib
import json
import os
import re
import time
from datetime import datetime, timezone
from pathlib import Path

from .. import __version__
from . import cache_dir, code_fingerprint, enabled
from .store import read_entry, stats, write_entry

__all__ = ["run_inputs", "replay_run", "store_run", "KIND"]

KIND = "run"
_FILE = re.compile(r"^(?:(?:figures|equations|simulations|solutions)/)?[A-Za-z0-9_][A-Za-z0-9_.\-]{0,150}$")
_LIBRARIES = ("sympy", "symengine", "numpy", "scipy", "matplotlib", "jinja2", "latex2mathml", "weasyprint",
              "ziamath", "pyyaml", "click")


def _sha(path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def _library_versions() -> dict:
    from importlib import metadata
    out = {}
    for name in _LIBRARIES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = None
    return out


def _templates() -> str:
    from ..resources import resource_dir
    h = hashlib.sha256()
    try:
        folder = resource_dir("templates")
    except FileNotFoundError:
        return ""
    for f in sorted(p for p in folder.rglob("*") if p.is_file()):
        h.update(str(f.relative_to(folder)).encode())
        h.update(f.read_bytes())
    return h.hexdigest()


def run_inputs(study_ref, formats=None, baseline=None) -> dict | None:
    """The key of a run (see the module docstring), or None when it cannot be replayed: the cache
    is off, or the study or its system cannot be found or read (the run then says why)."""
    if not enabled() or os.environ.get("NHSTUDY_REPLAY", "").strip().lower() in ("0", "false", "no", "off"):
        return None
    from ..errors import InputError
    from ..limits import stage_seconds
    from ..resources import resolve_file
    from ..yaml_reader import ReadError, read_yaml
    try:
        study_path = resolve_file("studies", study_ref)
        data, _ = read_yaml(study_path)
        system = data.get("system") if isinstance(data, dict) else None
        if not isinstance(system, str):
            return None
        system_path = resolve_file("systems", system, relative_to=study_path.parent)
        files = {"study": _sha(study_path), "system": _sha(system_path)}
        if baseline is not None:
            files["baseline"] = _sha(baseline)
    except (InputError, ReadError, OSError, ValueError, TypeError):
        return None
    if isinstance(data, dict) and data.get("sweeps"):
        return None
    return {"study": str(study_ref), "study_path": str(study_path), "cwd": os.getcwd(), "files": files,
            "formats": sorted(formats) if formats else None, "baseline": None if baseline is None else str(baseline),
            "time_limit": stage_seconds(), "backend": os.environ.get("NHSTUDY_BACKEND") or None,
            "nhstudy": __version__, "code": code_fingerprint((".",)), "templates": _templates(),
            "libraries": _library_versions()}


def _files_of(payload) -> dict | None:
    """{relative path: bytes} of a stored run, or None when the entry is not one nhstudy wrote."""
    files = payload.get("files") if isinstance(payload, dict) else None
    if not isinstance(files, dict) or "results.json" not in files or payload.get("exit_code") not in (0, 1):
        return None
    out = {}
    for rel, data in files.items():
        if not isinstance(rel, str) or not _FILE.match(rel) or not isinstance(data, str):
            return None
        try:
            out[rel] = base64.b64decode(data.encode("ascii"), validate=True)
        except (ValueError, UnicodeEncodeError):
            return None
    return out


def replay_run(inputs, out_dir=None, quiet=False, stream=None, command=None):
    """The stored run for ``inputs`` written into ``out_dir`` (a RunOutcome), or None when there is
    none (or it is damaged: counted, and the run computes and stores it again)."""
    from ..outdir import check_out_dir, release, staging_dir, swap_in
    from ..progress import Progress, RunOutcome, default_out_dir
    from ..summary import shown_summary
    if inputs is None:
        return None
    t0 = time.perf_counter()
    payload = read_entry(cache_dir(), KIND, inputs)
    if payload is None:
        return None
    files = _files_of(payload)
    try:
        results = json.loads(files["results.json"].decode("utf-8")) if files else None
    except (ValueError, UnicodeDecodeError):
        results = None
    if not isinstance(results, dict) or not isinstance(results.get("provenance"), dict):
        stats["corrupt"] += 1
        return None
    progress = Progress(quiet, stream)
    out_dir = check_out_dir(out_dir if out_dir is not None else default_out_dir(inputs["study_path"]))
    title = (results.get("study") or {}).get("title") or inputs["study"]
    progress.log(f"study {title} ({inputs['study_path']}) -> {out_dir}")
    computed = results["provenance"]
    progress.log(f"replayed from the cache: the study, its system and nhstudy are unchanged since the run of "
                 f"{computed.get('started')}; nothing was computed")
    results["provenance"] = {
        **computed, "command": command or f"nhstudy run {inputs['study']}",
        "started": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "reused": {KIND: {"reused": 1, "computed": 0}},
        "replayed": {"started": computed.get("started"), "command": computed.get("command"),
                     "timings": computed.get("timings"), "reused": computed.get("reused")}}
    staging = staging_dir(out_dir)
    try:
        for rel, data in files.items():
            target = staging / rel
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(data)
        results["provenance"]["timings"] = {"replay": round(time.perf_counter() - t0, 4)}
        (staging / "results.json").write_text(json.dumps(results, indent=2, allow_nan=False) + "\n", encoding="utf-8")
        swap_in(staging, out_dir)
    except BaseException:
        import shutil
        shutil.rmtree(staging, ignore_errors=True)
        release(staging)
        raise
    stats["run_hit"] += 1
    names = [n for n in ("report.html", "report.pdf") if n in files] + ["results.json"]
    outcome = RunOutcome(int(payload["exit_code"]), out_dir, results, names)
    progress.summary(shown_summary(results, out_dir, names, outcome.exit_code, quiet))
    return outcome


def store_run(inputs, staging: Path, exit_code: int) -> bool:
    """Store the output folder ``staging`` of a finished run under ``inputs`` (every file inside the
    report's own folders, or nothing)."""
    if inputs is None or exit_code not in (0, 1):
        return False
    staging = Path(staging)
    files = {}
    for f in sorted(p for p in staging.rglob("*") if p.is_file()):
        rel = f.relative_to(staging).as_posix()
        if not _FILE.match(rel):
            stats["unstorable"] += 1
            return False
        files[rel] = base64.b64encode(f.read_bytes()).decode("ascii")
    if "results.json" not in files:
        return False
    return write_entry(cache_dir(), KIND, inputs, {"exit_code": int(exit_code), "files": files})

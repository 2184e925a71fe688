"""Building a deploy bundle: policy + FLC (+ calibration) + manifest, as a reproducible gzip tar archive.

Members are written with mtime 0, owner 0/0 and mode 0644 (and the gzip header without a time stamp), so the same
inputs from the same source revision give the same archive bytes.
"""

from __future__ import annotations

import csv
import gzip
import hashlib
import io
import os
import platform
import tarfile
from importlib import metadata
from pathlib import Path
from typing import Optional

from dribble.core.configloader import read_layer
from dribble.core.nao_model import JOINT_ORDER_VERSION
from dribble.core.provenance import REPO_ROOT, git_revision
from dribble.robot.bundle.manifest import (
    FORMAT_VERSION,
    MANIFEST_NAME,
    BundleError,
    check_manifest,
    installed_versions,
    manifest_bytes,
)
from dribble.robot.bundle.signing import SIGNATURE_NAME, load_private_key, sign_manifest

DEFAULT_VALIDATION = REPO_ROOT / "results" / "validation_sim" / "validation.csv"


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        for chunk in iter(lambda: f.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def _number(text: str):
    try:
        value = float(text)
    except ValueError:
        return text
    return int(value) if value.is_integer() and "." not in text and "e" not in text.lower() else value


def read_validation(path: Path) -> dict:
    """The validation indices table (dribble validate's validation.csv) as {"source", "rows"}."""
    try:
        with path.open(newline="", encoding="utf-8") as f:
            # the provenance of a published results table comes first as `#` lines (results registry)
            lines = [line for line in f if not line.startswith("#")]
        rows = []
        for n, row in enumerate(csv.DictReader(lines), start=2):
            if None in row or None in row.values():
                raise BundleError(f"{path}: validation table row {n} has another number of columns than its header")
            rows.append({k: _number(v) for k, v in row.items()})
    except FileNotFoundError:
        raise BundleError(f"{path}: validation file not found (--validation)") from None
    except (OSError, UnicodeDecodeError, csv.Error) as exc:
        raise BundleError(f"{path}: cannot read the validation table ({exc})") from None
    if not rows:
        raise BundleError(f"{path}: validation table has no rows")
    try:
        source = str(path.resolve().relative_to(REPO_ROOT))
    except ValueError:
        source = path.name
    return {"source": source, "rows": rows}


def python_requirement() -> str:
    try:
        return metadata.metadata("nao-dribble").get("Requires-Python") or f">={platform.python_version()}"
    except metadata.PackageNotFoundError:
        major, minor, _ = platform.python_version_tuple()
        return f">={major}.{minor}"


def build_manifest(policy: Path, flc: Path, calibration: Optional[Path], validation: Optional[Path]) -> dict:
    """The manifest of a bundle of these files (each is checked to load first)."""
    from behaviour.rl.policy import InterpolatedPolicy  # noqa: PLC0415 (the policy stack only when building)

    policy_metadata = InterpolatedPolicy.load(policy).metadata
    read_layer(flc, "FLC parameters (--flc)")
    if calibration is not None:
        read_layer(calibration, "calibration (--calibration)")
    files = []
    for role, path in (("policy", policy), ("flc", flc), ("calibration", calibration)):
        if path is not None:
            files.append({"role": role, "path": f"{role}/{path.name}", "bytes": path.stat().st_size,
                          "sha256": _sha256(path)})
    manifest = {
        "format_version": FORMAT_VERSION,
        "files": files,
        "joint_order_version": JOINT_ORDER_VERSION,
        "git_revision": git_revision(),
        "policy": {"metadata": policy_metadata,
                   "validation": read_validation(validation) if validation is not None else None},
        "requires": {"python": python_requirement(), "built_with_python": platform.python_version(),
                     "packages": installed_versions()},
    }
    return check_manifest(manifest)


def _tar_info(name: str, size: int) -> tarfile.TarInfo:
    info = tarfile.TarInfo(name)
    info.size = size
    info.mtime = 0
    info.mode = 0o644
    info.uid = info.gid = 0
    info.uname = info.gname = ""
    return info


def write_bundle(out: Path, manifest: dict, sources: dict[str, Path], signing_key=None) -> None:
    """Write the archive: manifest first, its signature (with `signing_key`), then the listed files (`sources` maps
    member path -> source file). Ed25519 signatures are deterministic: signed builds stay reproducible."""
    tmp = out.with_name(out.name + ".partial")
    try:
        with tmp.open("wb") as raw, gzip.GzipFile(filename="", mode="wb", fileobj=raw, mtime=0) as gz, \
                tarfile.open(fileobj=gz, mode="w", format=tarfile.PAX_FORMAT) as tar:
            data = manifest_bytes(manifest)
            tar.addfile(_tar_info(MANIFEST_NAME, len(data)), io.BytesIO(data))
            if signing_key is not None:
                sig = sign_manifest(data, signing_key)
                tar.addfile(_tar_info(SIGNATURE_NAME, len(sig)), io.BytesIO(sig))
            for entry in manifest["files"]:
                with sources[entry["path"]].open("rb") as f:
                    tar.addfile(_tar_info(entry["path"], entry["bytes"]), f)
        os.replace(tmp, out)
    finally:
        tmp.unlink(missing_ok=True)


def build_bundle(out: Path, policy: Path, flc: Path, calibration: Optional[Path] = None,
                 validation: Optional[Path] = None, overwrite: bool = False, sign: Optional[Path] = None) -> dict:
    """Build the bundle `out` (NAME.tar.gz) and return its manifest; `sign`: an ed25519 private key file to sign the
    manifest with (dribble/robot/bundle/signing.py)."""
    signing_key = load_private_key(Path(sign)) if sign is not None else None
    out = Path(out)
    if not out.name.endswith(".tar.gz"):
        raise BundleError(f"{out}: a bundle's file name must end in .tar.gz")
    if out.exists() and not overwrite:
        raise BundleError(f"{out}: exists already (use --force to replace it)")
    if not out.parent.is_dir():
        raise BundleError(f"{out.parent}: output folder does not exist")
    for what, path in (("--policy", policy), ("--flc", flc), ("--calibration", calibration)):
        if path is not None and not Path(path).is_file():
            raise BundleError(f"{path}: file not found ({what})")
    policy, flc = Path(policy), Path(flc)
    calibration = Path(calibration) if calibration is not None else None
    manifest = build_manifest(policy, flc, calibration, Path(validation) if validation is not None else None)
    sources = {e["path"]: {"policy": policy, "flc": flc, "calibration": calibration}[e["role"]]
               for e in manifest["files"]}
    write_bundle(out, manifest, sources, signing_key)
    return manifest

"""Shared fixtures of the interop checks: where the packaged FMUs and release binaries are."""
import json
import os
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("GUST_UQ_FMU_DIR", ROOT / "target" / "fmu"))
RELEASE = ROOT / "target" / "release"


def fmu_path(identifier: str) -> pathlib.Path:
    """Path of a packaged unit; fails with the command that makes it when it is missing."""
    path = FMU_DIR / f"{identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask package --fixtures` first")
    return path


class LogRecorder:
    """An FMPy logger callback that keeps every message the FMU sends."""

    def __init__(self):
        self.messages = []

    def __call__(self, component, instance_name, status, category, message):
        self.messages.append((instance_name.decode(), status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m[3] for m in self.messages)


GUST_UQ = RELEASE / "gust-uq"


def gust_uq(args, payload):
    """Runs `target/release/gust-uq ARGS` with `payload` as JSON on stdin; returns its JSON answer."""
    if not GUST_UQ.exists():
        pytest.fail(f"{GUST_UQ} is missing: build it with `cargo build --release -p uq`")
    out = subprocess.run([str(GUST_UQ), *args], input=json.dumps(payload), capture_output=True, text=True, check=False)
    assert out.returncode == 0, f"gust-uq {' '.join(args)} failed: {out.stderr}"
    return json.loads(out.stdout)

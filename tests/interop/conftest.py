"""Shared fixtures of the interop checks: where the packaged FMUs and release binaries are."""
import csv
import json
import os
import pathlib
import subprocess

import pytest
from ctypes import byref
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CallbackLoggerTYPE, printLogMessage
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
FMU_DIR = pathlib.Path(os.environ.get("GUST_UQ_FMU_DIR", ROOT / "target" / "fmu"))
RELEASE = ROOT / "target" / "release"


def fmu_path(identifier: str) -> pathlib.Path:
    """Path of a packaged unit; fails with the command that makes it when it is missing."""
    path = FMU_DIR / f"{identifier}.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask package --fixtures` first")
    return path


# FMPy formats the variadic FMI 1.0/2.0 log messages in a native proxy that keeps one
# process-wide pointer to the Python logger of the FMU instantiated last with a custom logger
# (`logger=` of simulate_fmu), and its default callbacks go through that proxy too. Once such
# a logger is freed, the next FMU that logs through the default callbacks calls freed memory
# and the interpreter dies with a segmentation fault. After each test the pointer is set back
# to FMPy's own printer, kept alive here for the whole session.
_PRINT_LOG_MESSAGE = fmi2CallbackLoggerTYPE(printLogMessage)


@pytest.fixture(autouse=True)
def fmpy_default_logger():
    """Points FMPy's logger proxy back at its default printer after the test."""
    yield
    callbacks = fmi2CallbackFunctions()
    callbacks.logger = _PRINT_LOG_MESSAGE
    addLoggerProxy(byref(callbacks))


class LogRecorder:
    """An FMPy logger callback that keeps every message the FMU sends."""

    def __init__(self):
        self.messages = []

    def __call__(self, component, instance_name, status, category, message):
        self.messages.append((instance_name.decode(), status, category.decode(), message.decode()))

    def text(self):
        return "\n".join(m[3] for m in self.messages)


def master_binary() -> pathlib.Path:
    """`target/release/master`; fails with the command that builds it when it is missing."""
    path = RELEASE / "master"
    if not path.exists():
        pytest.fail(f"{path} is missing: build it with `cargo build --release -p master`")
    return path


def run_master(system, tmp_path, *args, csv_name="out.csv"):
    """Runs `master run SYSTEM ARGS --out tmp_path/csv_name`; returns {column: list of text cells}."""
    out = tmp_path / csv_name
    cmd = [str(master_binary()), "run", str(system), "--quiet", "--out", str(out), *map(str, args)]
    done = subprocess.run(cmd, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert header[0] == "time"
    return {name: [r[k] for r in body] for k, name in enumerate(header)}


_SUMMARY = []


def report(line: str):
    """Prints an agreement figure now (seen with `pytest -s`) and again in a section at the
    end of the session, which `pytest -q` (as tests/run.sh runs it) shows as well."""
    print(line)
    _SUMMARY.append(line)


def pytest_terminal_summary(terminalreporter):
    if _SUMMARY:
        terminalreporter.section("agreement figures")
        for line in _SUMMARY:
            terminalreporter.write_line(line)


GUST_UQ = RELEASE / "gust-uq"


def gust_uq(args, payload):
    """Runs `target/release/gust-uq ARGS` with `payload` as JSON on stdin; returns its JSON answer."""
    if not GUST_UQ.exists():
        pytest.fail(f"{GUST_UQ} is missing: build it with `cargo build --release -p uq`")
    out = subprocess.run([str(GUST_UQ), *args], input=json.dumps(payload), capture_output=True, text=True, check=False)
    assert out.returncode == 0, f"gust-uq {' '.join(args)} failed: {out.stderr}"
    return json.loads(out.stdout)


@pytest.fixture(scope="session")
def fmi3c_fmus(tmp_path_factory):
    """The FMI 3.0 FMUs written in C (tests/fmi3c), built once per session: {name: .fmu path}."""
    from fmi3c import build_all

    return build_all(tmp_path_factory.mktemp("fmi3c"))

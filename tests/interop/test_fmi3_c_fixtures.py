"""The FMI 3.0 Co-Simulation FMUs written in C (tests/fmi3c), against FMPy and our master.

- FMPy validates all three; each library exports the 75 functions of fmi3Functions.h and
  refuses a foreign instantiationToken.
- feedthrough3 under FMPy gives the closed-form outputs of every type, the arrays follow the
  structural parameter n, and n is refused outside Configuration Mode.
- oscillator3 under FMPy equals RK4 re-implemented here (1e-12), its energy shrinks by exactly
  RK4's amplification factor, it stays within RK4's phase error of the exact solution, ends at
  stop_at, and a saved FMU state replays the same trajectory.
- clocked3 samples its input at the ticks of its input clock in FMPy's event mode.
- Our master (`GUST_MASTER`, default target/release/master) on feedthrough3 and oscillator3
  writes FMPy's numbers bit for bit, and refuses clocked3 because of its clock.
"""
import csv
import math
import os
import pathlib
import re
import shutil
import subprocess
from ctypes import CDLL

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi3 import FMU3Slave
from fmpy.simulation import apply_start_values
from fmpy.validation import validate_fmu

from conftest import ROOT, report

H = 0.125  # communication step [s]: a power of two, so every communication point is exact
FEED_STOP = 2.0
FEED_START = {
    "p_Float32": 1.5, "u_Float32": 0.3,
    "p_Float64": 3.0, "u_Float64": -0.7,
    "p_Int8": 100, "u_Int8": -7,
    "p_UInt8": 200, "u_UInt8": 5,
    "p_Int16": -1234, "u_Int16": 30000,
    "p_UInt16": 300, "u_UInt16": 60000,
    "p_Int32": -2_000_000_000, "u_Int32": 11,
    "p_UInt32": 70000, "u_UInt32": 4_000_000_000,
    "p_Int64": -(2**62), "u_Int64": 13,
    "p_UInt64": 5_000_000_000, "u_UInt64": 2**63,
    "p_Boolean": True, "u_Boolean": False,
    "p_String": "alpha", "u_String": 'beta, "quoted"',
    "p_Binary": "ff00", "u_Binary": "deadbeef",
    "p_Enumeration": 3, "u_Enumeration": 2,
}
INT_TYPES = ["Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64"]
OSC_START = {"omega": 3.0, "x0": 0.5, "v0": 1.25}
DT = 0.01  # fixedInternalStepSize of oscillator3 [s]


def fmi3_functions():
    """The 75 names of fmi3Functions.h, as listed by fmi-export (FUNCTIONS in abi.rs)."""
    text = (ROOT / "fmi-export" / "src" / "fmi3" / "abi.rs").read_text()
    body = text[text.index("FUNCTIONS"):]
    return re.findall(r'"(fmi3\w+)"', body[: body.index("];")])


@pytest.mark.parametrize("name", ["feedthrough3", "oscillator3", "clocked3"])
def test_fmpy_validates_the_c_fixture(fmi3c_fmus, name):
    assert validate_fmu(str(fmi3c_fmus[name])) == []


@pytest.mark.parametrize("name", ["feedthrough3", "oscillator3", "clocked3"])
def test_the_library_exports_every_fmi3_function(fmi3c_fmus, name, tmp_path):
    names = fmi3_functions()
    assert len(names) == 75 and len(set(names)) == 75
    unzipped = extract(str(fmi3c_fmus[name]), str(tmp_path / name))
    library = CDLL(str(pathlib.Path(unzipped) / "binaries" / "x86_64-linux" / f"{name}.so"))
    missing = [f for f in names if not hasattr(library, f)]
    assert missing == []


class Messages:
    """An FMI 3.0 logMessage callback that keeps (status, category, message)."""

    def __init__(self):
        self.seen = []

    def __call__(self, env, status, category, message):
        self.seen.append((status, category.decode(), message.decode()))


def slave(path, instance_name, guid=None, **instantiate):
    """An instantiated FMU3Slave of `path` (guid: the token to present) and its log."""
    md = read_model_description(str(path))
    unzipped = extract(str(path))
    fmu = FMU3Slave(guid=guid or md.guid, unzipDirectory=unzipped,
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=instance_name)
    log = Messages()
    fmu.instantiate(logMessage=log, **instantiate)
    fmu.unzipped = unzipped
    return fmu, md, log


def test_a_foreign_instantiation_token_is_refused_with_a_message(fmi3c_fmus):
    log = Messages()
    md = read_model_description(str(fmi3c_fmus["oscillator3"]))
    unzipped = extract(str(fmi3c_fmus["oscillator3"]))
    try:
        fmu = FMU3Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped,
                        modelIdentifier="oscillator3", instanceName="wrong")
        with pytest.raises(Exception, match="Failed to instantiate"):
            fmu.instantiate(logMessage=log)
        assert any(s == 3 and "instantiationToken" in m and md.guid in m for s, _, m in log.seen), log.seen
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)


def feedthrough_expected(time):
    """Every output of feedthrough3 at the communication points `time`, from FEED_START."""
    s = FEED_START
    k = list(range(len(time)))  # Python ints: the 64-bit sums must not pass through int64
    t = np.asarray(time, dtype=np.float64)
    e = {
        "y_Float32": np.float32(s["p_Float32"]) * np.float32(s["u_Float32"]) + t.astype(np.float32),
        "y_Float64": s["p_Float64"] * s["u_Float64"] + t,
        "y_Boolean": [bool(s["u_Boolean"]) ^ bool(s["p_Boolean"]) ^ bool(j % 2) for j in k],
        "y_String": [f"{s['p_String']}/{s['u_String']}/{j}" for j in k],
        "y_Binary": [bytes.fromhex(s["u_Binary"])[::-1] + bytes.fromhex(s["p_Binary"]) + bytes([j % 256])
                     for j in k],
        "y_Enumeration": [1 + (s["u_Enumeration"] - 1 + s["p_Enumeration"] - 1 + j) % 3 for j in k],
        "y_vec": np.array([[(i + 1) * u + tj for i, u in enumerate([1.5, 2.5, 3.5])] for tj in t]),
        "y_mat": np.array([[[(i + 1) * tj + (j + 1) for j in range(3)] for i in range(2)] for tj in t]),
        "steps": k,
    }
    for T in INT_TYPES:
        e[f"y_{T}"] = [s[f"u_{T}"] + s[f"p_{T}"] + j for j in k]
        info = np.iinfo(getattr(np, T.lower()))
        assert all(info.min <= v <= info.max for v in e[f"y_{T}"]), f"y_{T} would wrap: change FEED_START"
    return e


def fmpy_text_outputs(path, start, stop):
    """y_String and y_Binary of feedthrough3 at every communication point, read through FMPy's
    FMU3Slave (simulate_fmu records numbers only)."""
    fmu, md, _ = slave(path, "feedthrough3")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    try:
        apply_start_values(fmu, md, start)
        fmu.enterInitializationMode(startTime=0.0, stopTime=stop)
        fmu.exitInitializationMode()
        strings, binaries = [], []
        for n in range(round(stop / H) + 1):
            if n > 0:
                fmu.doStep(currentCommunicationPoint=(n - 1) * H, communicationStepSize=H)
            strings += fmu.getString([vr["y_String"]])
            binaries += fmu.getBinary([vr["y_Binary"]])
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(fmu.unzipped, ignore_errors=True)
    return strings, binaries


def simulate_feedthrough(path):
    """FMPy's simulate_fmu run of feedthrough3 with FEED_START, plus its text outputs."""
    res = simulate_fmu(str(path), stop_time=FEED_STOP, output_interval=H, start_values=dict(FEED_START))
    strings, binaries = fmpy_text_outputs(path, dict(FEED_START), FEED_STOP)
    return res, strings, binaries


def test_feedthrough3_under_fmpy_gives_the_closed_form_outputs(fmi3c_fmus):
    res, strings, binaries = simulate_feedthrough(fmi3c_fmus["feedthrough3"])
    assert np.array_equal(res["time"], np.arange(len(res)) * H) and res["time"][-1] == FEED_STOP
    e = feedthrough_expected(res["time"])
    assert res["y_Float32"].dtype == np.float32
    assert np.array_equal(res["y_Float32"], e["y_Float32"])
    assert np.array_equal(res["y_Float64"], e["y_Float64"])
    for T in INT_TYPES:
        assert res[f"y_{T}"].tolist() == e[f"y_{T}"], T
    for name in ["y_Boolean", "y_Enumeration", "steps"]:
        assert res[name].tolist() == e[name], name
    assert np.array_equal(res["y_vec"], e["y_vec"]) and np.array_equal(res["y_mat"], e["y_mat"])
    assert strings == e["y_String"] and binaries == e["y_Binary"]
    report(f"feedthrough3 under FMPy: {len(res)} points x {len(res.dtype.names) - 1} numeric and 2 text outputs "
           f"equal the closed forms exactly (last y_String {strings[-1]!r}, y_Binary {binaries[-1].hex()})")


def test_the_structural_parameter_n_sizes_the_arrays_in_configuration_mode(fmi3c_fmus):
    fmu, md, log = slave(fmi3c_fmus["feedthrough3"], "resized")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    try:
        fmu.enterConfigurationMode()
        fmu.setUInt64([vr["n"]], [5])
        fmu.exitConfigurationMode()
        fmu.enterInitializationMode(startTime=0.0)
        with pytest.raises(FMICallException):
            fmu.setUInt64([vr["n"]], [4])
        assert "structural parameter n cannot be set in Initialization Mode" in log.seen[-1][2]
        u = [0.5, -1.0, 2.0, 4.0, 8.0]
        fmu.setFloat64([vr["u_vec"]], u)
        with pytest.raises(FMICallException):
            fmu.getFloat64([vr["y_vec"]], nValues=3)  # y_vec has 5 elements now
        fmu.exitInitializationMode()
        fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=H)
        assert fmu.getFloat64([vr["y_vec"], vr["y_Float64"]], nValues=6) == \
            [(i + 1) * ui + H for i, ui in enumerate(u)] + [2.0 * 0.5 + H]
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(fmu.unzipped, ignore_errors=True)


def rk4_reference(omega, x0, v0, spans):
    """x, v after each communication step of length `spans[i]`: RK4 with internal steps of DT
    and one remainder step per span, as oscillator3 documents (Hairer et al., table II.1.2)."""
    def rk4(x, v, h):
        w2 = omega * omega
        k1x, k1v = v, -w2 * x
        k2x, k2v = v + 0.5 * h * k1v, -w2 * (x + 0.5 * h * k1x)
        k3x, k3v = v + 0.5 * h * k2v, -w2 * (x + 0.5 * h * k2x)
        k4x, k4v = v + h * k3v, -w2 * (x + h * k3x)
        return (x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
                v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v))

    x, v, xs, vs, substeps = np.float64(x0), np.float64(v0), [x0], [v0], [[]]
    for span in spans:
        whole = math.floor(span / DT + 1e-9)
        hs = [DT] * whole + ([span - whole * DT] if span - whole * DT > 1e-9 * DT else [])
        for h in hs:
            x, v = rk4(x, v, np.float64(h))
        xs.append(x), vs.append(v), substeps.append(hs)
    return np.array(xs), np.array(vs), substeps


def simulate_oscillator(path, stop, **start):
    return simulate_fmu(str(path), stop_time=stop, output_interval=H, early_return_allowed=True,
                        start_values={**OSC_START, **start})


def test_oscillator3_under_fmpy_is_rk4_and_loses_energy_as_rk4_must(fmi3c_fmus):
    res = simulate_oscillator(fmi3c_fmus["oscillator3"], 5.0)
    t = res["time"]
    assert np.array_equal(t, np.arange(len(res)) * H) and t[-1] == 5.0
    omega, x0, v0 = OSC_START["omega"], OSC_START["x0"], OSC_START["v0"]
    x, v, substeps = rk4_reference(omega, x0, v0, np.diff(t))
    assert [len(s) for s in substeps[1:3]] == [13, 13], "0.125 s = 12 steps of 0.01 s + 0.005 s"
    dev = max(np.max(np.abs(res["x"] - x)), np.max(np.abs(res["v"] - v)))
    assert dev <= 1e-12, dev
    assert np.array_equal(res["x_f32"], x.astype(np.float32))
    # RK4 multiplies z = omega x + i v by R(-i theta), theta = omega h, each step:
    # |R|^2 = 1 - theta^6/72 + theta^8/576 (energy), arg R = atan2(theta - theta^3/6, ...).
    theta = [np.array(s) * omega for s in substeps]
    gain = np.cumprod([np.prod(1 - th**6 / 72 + th**8 / 576) for th in theta])
    e0 = 0.5 * (v0**2 + omega**2 * x0**2)
    energy_dev = np.max(np.abs(res["energy"] / e0 - gain))
    assert np.all(np.diff(res["energy"]) < 0), "RK4 damps a harmonic oscillator"
    assert energy_dev <= 1e-13, energy_dev
    assert np.array_equal(res["energy"], 0.5 * (res["v"] * res["v"] + omega * omega * res["x"] * res["x"]))
    # Distance to the exact solution: at most amplitude x (phase lag + amplitude loss).
    phase = np.cumsum([np.sum(th - np.arctan2(th - th**3 / 6, 1 - th**2 / 2 + th**4 / 24)) for th in theta])
    amplitude = math.hypot(x0, v0 / omega)
    bound = amplitude * (phase + (1 - np.sqrt(gain))) + 1e-14
    exact = x0 * np.cos(omega * t) + v0 / omega * np.sin(omega * t)
    err = np.abs(res["x"] - exact)
    assert np.all(err <= bound), np.max(err - bound)
    assert np.max(err) >= 0.2 * bound[-1], "the bound is far from tight: check the error model"
    report(f"oscillator3 under FMPy: |FMU - RK4 here| = {dev:.1e}; energy/E0 vs prod |R|^2: "
           f"{energy_dev:.1e} (lost {1 - gain[-1]:.2e}); |x - exact| max {np.max(err):.2e} <= {bound[-1]:.2e}")


def test_oscillator3_ends_the_simulation_at_stop_at(fmi3c_fmus):
    res = simulate_oscillator(fmi3c_fmus["oscillator3"], 1.0, stop_at=0.3)
    t = res["time"]
    assert t[-1] == 0.3 and np.array_equal(t[:-1], np.arange(len(res) - 1) * H), t
    x, v, substeps = rk4_reference(OSC_START["omega"], OSC_START["x0"], OSC_START["v0"], np.diff(t))
    assert len(substeps[-1]) == 5, "0.3 - 0.25 = 5 internal steps"
    assert np.max(np.abs(res["x"] - x)) <= 1e-12 and np.max(np.abs(res["v"] - v)) <= 1e-12


def test_oscillator3_state_restored_replays_the_trajectory(fmi3c_fmus):
    fmu, md, log = slave(fmi3c_fmus["oscillator3"], "state", earlyReturnAllowed=True)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    outs = [vr["x"], vr["v"], vr["energy"]]
    try:
        fmu.setFloat64([vr["omega"], vr["stop_at"]], [3.0, 4.0])
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()

        def run(first, last):
            rows = []
            for n in range(first, last):
                _, terminate, _, reached = fmu.doStep(currentCommunicationPoint=n * H, communicationStepSize=H)
                rows.append(fmu.getFloat64(outs) + [terminate, reached])
            return rows

        run(0, 10)
        state = fmu.getFMUState()
        first = run(10, 32)
        fmu.setFMUState(state)
        again = run(10, 32)
        fmu.freeFMUState(state)
        assert first == again and first[0][:3] != first[-1][:3]
        assert first[-1][3:] == [True, 4.0] and not any(r[3] for r in first[:-1])
        with pytest.raises(FMICallException):
            fmu.doStep(currentCommunicationPoint=4.0, communicationStepSize=H)
        assert "the simulation ended at stop_at = 4" in log.seen[-1][2]
        with pytest.raises(FMICallException):
            fmu.serializeFMUState(fmu.getFMUState())
        assert "canSerializeFMUState is false" in log.seen[-1][2]
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(fmu.unzipped, ignore_errors=True)


def test_clocked3_samples_its_input_at_the_ticks_in_event_mode(fmi3c_fmus):
    fmu, md, log = slave(fmi3c_fmus["clocked3"], "clocked", eventModeUsed=True)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    assert md.coSimulation.hasEventMode and [v.name for v in md.modelVariables if v.type == "Clock"] == ["tick"]
    try:
        fmu.enterInitializationMode(startTime=0.0)
        fmu.exitInitializationMode()  # into Event Mode
        held = []
        for n in range(8):
            u = 0.5 * n * n
            fmu.setFloat64([vr["u"]], [u])
            if n % 3 == 0:
                fmu.setClock([vr["tick"]], [True])
            assert fmu.updateDiscreteStates()[0] is False
            held.append((fmu.getFloat64([vr["held"]])[0], fmu.getInt32([vr["ticks"]])[0]))
            fmu.enterStepMode()
            fmu.doStep(currentCommunicationPoint=n * H, communicationStepSize=H)
            fmu.enterEventMode()
        assert held == [(0.0, 1)] * 3 + [(4.5, 2)] * 3 + [(18.0, 3)] * 2
        fmu.enterStepMode()
        with pytest.raises(FMICallException):
            fmu.setClock([vr["tick"]], [True])
        assert "Event Mode only" in log.seen[-1][2]
        fmu.terminate()
        fmu.freeInstance()
    finally:
        shutil.rmtree(fmu.unzipped, ignore_errors=True)


def master_path() -> pathlib.Path:
    """Our master: $GUST_MASTER, else target/release/master (relative paths: to the repo root)."""
    path = pathlib.Path(os.environ.get("GUST_MASTER", "target/release/master"))
    return path if path.is_absolute() else ROOT / path


def master_run(fmu, tmp_path, stop, sets):
    """`master run FMU --stop STOP --step H --set comp.k=v ...`: (header, rows) of its CSV, or
    the completed process when it failed."""
    master = master_path()
    assert master.exists(), f"{master} is missing: `cargo build --release -p master`, or set GUST_MASTER"
    comp = fmu.stem
    out = tmp_path / f"{comp}.csv"
    cmd = [str(master), "run", str(fmu), "--quiet", "--stop", str(stop), "--step", str(H), "--out", str(out)]
    for name, value in sets.items():
        text = str(value).lower() if isinstance(value, bool) else str(value)
        cmd += ["--set", f"{comp}.{name}={text}"]
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        return done
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


def fmpy_columns(comp, res, texts):
    """FMPy's outputs as the master's CSV columns: {column: (kind, values)}."""
    cols = {"time": ("float", res["time"])}
    for name in res.dtype.names[1:]:
        values = res[name]
        kind = "float" if values.dtype.kind == "f" else "bool" if values.dtype.kind == "b" else "int"
        if values.ndim == 1:
            cols[f"{comp}.{name}"] = (kind, values)
        else:
            for index in np.ndindex(values.shape[1:]):
                label = ",".join(str(i + 1) for i in index)
                cols[f"{comp}.{name}[{label}]"] = (kind, values[(slice(None), *index)])
    for name, values in texts.items():
        cols[f"{comp}.{name}"] = ("text", values)
    return cols


def assert_master_equals_fmpy(fmu, tmp_path, stop, sets, res, texts):
    ran = master_run(fmu, tmp_path, stop, sets)
    assert isinstance(ran, tuple), (
        f"master run {fmu.name} failed with status {ran.returncode} (FMI 3.0 import of the master):\n{ran.stderr}")
    header, rows = ran
    expected = fmpy_columns(fmu.stem, res, texts)
    assert header[0] == "time" and len(header) == len(set(header)), header
    assert set(header) == set(expected), (
        f"columns of the master {sorted(set(header) ^ set(expected))} differ from FMPy's outputs")
    assert len(rows) == len(res), f"master wrote {len(rows)} rows, FMPy {len(res)}"
    for k, column in enumerate(header):
        kind, values = expected[column]
        cells = [r[k] for r in rows]
        if kind == "float":
            got = np.array([float(c) for c in cells])
            assert np.array_equal(got, np.asarray(values).astype(np.float64)), (column, cells, values)
        elif kind == "bool":
            assert cells == ["1" if b else "0" for b in values], column
        elif kind == "int":
            assert [int(c) for c in cells] == [int(v) for v in values], column
        else:
            assert cells == [v.hex() if isinstance(v, bytes) else v for v in values], column
    return len(rows), len(header)


def test_master_on_feedthrough3_writes_fmpys_numbers_exactly(fmi3c_fmus, tmp_path):
    fmu = fmi3c_fmus["feedthrough3"]
    res, strings, binaries = simulate_feedthrough(fmu)
    n_rows, n_cols = assert_master_equals_fmpy(fmu, tmp_path, FEED_STOP, FEED_START, res,
                                               {"y_String": strings, "y_Binary": binaries})
    report(f"master vs FMPy on feedthrough3: {n_rows} rows x {n_cols} columns identical (bitwise for floats)")


def test_master_on_oscillator3_writes_fmpys_numbers_exactly(fmi3c_fmus, tmp_path):
    fmu = fmi3c_fmus["oscillator3"]
    res = simulate_oscillator(fmu, 5.0)
    n_rows, n_cols = assert_master_equals_fmpy(fmu, tmp_path, 5.0, OSC_START, res, {})
    report(f"master vs FMPy on oscillator3: {n_rows} rows x {n_cols} columns identical (bitwise)")


def test_master_refuses_clocked3_naming_its_clock(fmi3c_fmus, tmp_path):
    ran = master_run(fmi3c_fmus["clocked3"], tmp_path, 1.0, {})
    assert not isinstance(ran, tuple), "the master ran an FMU with a Clock: it must refuse it"
    # The word clock(s) itself: the file name clocked3.fmu alone does not count.
    reason = ran.stderr.replace(str(fmi3c_fmus["clocked3"]), "FMU")
    assert ran.returncode != 0 and re.search(r"\bclocks?\b", reason, re.IGNORECASE), ran.stderr

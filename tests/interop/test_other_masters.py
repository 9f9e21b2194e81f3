"""The coupled case under two other FMI 2.0 co-simulation masters: libcosim (Open Simulation
Platform, through libcosimpy) and ecos (through ecospy). Each runs
examples/lpc_gust/system.ssd as an SSP folder and as the archive `master pack` writes from
it, and must give our master's tip-displacement history `struct.tip_dz` lagged by exactly one
communication step, to 1e-10 relative to the largest |tip_dz|.

Why a lag: both step Jacobi-style (every component steps t_n -> t_(n+1) with its inputs from
t_n), whereas our master steps Gauss-Seidel along the connections (docs/design.md section 7),
so our structure gets the loads of t_(n+1). The coupling is one way, aero -> struct, so the
loads F_n are the same under all three masters; our structure receives F_1, F_2, ... and
theirs F_0, F_1, ... The structure starts in static equilibrium under F_0, so their extra
first step (under F_0) leaves it where it was, and their history at t_(n+1) is ours at t_n.
"Where it was" holds to rounding: that step moves the tip by about 1e-14 m (the residual of
the static solve), which the undamped structure carries along; that is the difference left.

Why the baseline case and not the paper case: neither tool applies a component's
ParameterBindings one after the other as SSP 1.0 section 5.3.6 says. libcosim applies the
first binding of each component and keeps the others as named alternatives; ecos applies
none unless one parameter-set name is chosen at init. The paper case needs its second
bindings (flight.ssv on aero, structure.ssv on struct: gust onset, start at rest, ribs), so
under both tools it runs another case. The baseline's parameter files restate the start
values of its FMUs, which the test checks first, so all three masters run the same system
(one run takes about a second).

A master gives identical histories on the folder and on the archive: the packed archive is
the same system to them too. libtbb12 (Debian) must be installed for ecos.
"""
import os
import pathlib
import subprocess
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest

from conftest import ROOT, master_binary, report, run_master

SYSTEM = ROOT / "examples" / "lpc_gust" / "system.ssd"
COMPONENT, VARIABLE = "struct", "tip_dz"
TOL = 1e-10
SSD_NS = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
SSV_NS = "{http://ssp-standard.org/SSP1/SystemStructureParameterValues}"


def experiment(ssd: pathlib.Path):
    """(stop time [s], communication step [s]) from the system file's DefaultExperiment."""
    de = ET.parse(ssd).getroot().find(f"{SSD_NS}DefaultExperiment")
    step = next(float(e.get("stepSize")) for e in de.iter() if e.get("stepSize") is not None)
    return float(de.get("stopTime")), step


STOP, STEP = experiment(SYSTEM)
STEPS = round(STOP / STEP)


def bound_values_off_defaults(ssd: pathlib.Path):
    """[(component, parameter, value in the .ssv, start value in the FMU)] for every parameter a
    ParameterBinding of `ssd` sets to other than the start value its FMU declares."""
    off = []
    for comp in ET.parse(ssd).getroot().iter(f"{SSD_NS}Component"):
        path = (ssd.parent / comp.get("source")).resolve()
        if not path.exists():
            pytest.fail(f"{path} is missing: run `cargo xtask package` first")
        with zipfile.ZipFile(path) as fmu:
            md = ET.fromstring(fmu.read("modelDescription.xml"))
        start = {v.get("name"): v[0].get("start") for v in md.iter("ScalarVariable")}
        for binding in comp.iter(f"{SSD_NS}ParameterBinding"):
            for p in ET.parse(ssd.parent / binding.get("source")).getroot().iter(f"{SSV_NS}Parameter"):
                kind, value = p[0].tag.removeprefix(SSV_NS), p[0].get("value")
                default = start.get(p.get("name"))
                same = default is not None and (float(value) == float(default) if kind in ("Real", "Integer") else value == default)
                if not same:
                    off.append((comp.get("name"), p.get("name"), value, default))
    return off


def ssp_folder(ssd: pathlib.Path, dest: pathlib.Path) -> pathlib.Path:
    """An SSP folder (SSP 1.0 section 8, unpacked) of `ssd` without copying or rewriting it:
    `SystemStructure.ssd` is a link to `ssd`, placed so deep in `dest` that every relative
    `source` of it, linked there too, resolves to the file it names next to `ssd`."""
    sources = {e.get("source") for e in ET.parse(ssd).getroot().iter() if e.get("source")}
    depth = max(pathlib.PurePosixPath(s).parts.count("..") for s in sources)
    folder = dest.joinpath(*[f"d{k}" for k in range(depth)])
    folder.mkdir(parents=True)
    (folder / "SystemStructure.ssd").symlink_to(ssd)
    for s in sources:
        link = pathlib.Path(os.path.normpath(folder / s))
        assert link.is_relative_to(dest), s
        link.parent.mkdir(parents=True, exist_ok=True)
        link.symlink_to((ssd.parent / s).resolve())
    return folder


@pytest.fixture(scope="module")
def case(tmp_path_factory):
    """Our master's tip history on system.ssd, the packed archive, and the SSP folder; our
    master's CSVs of the .ssd and of the archive must be the same text in every cell."""
    off = bound_values_off_defaults(SYSTEM)
    assert not off, f"libcosim and ecos do not apply these bindings of {SYSTEM.name} (see the module doc): {off}"
    tmp = tmp_path_factory.mktemp("lpc_gust")
    ssp = tmp / "lpc_gust.ssp"
    done = subprocess.run([str(master_binary()), "pack", str(SYSTEM), "--out", str(ssp)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    ours = run_master(SYSTEM, tmp, "--no-figures", csv_name="ssd.csv")
    packed = run_master(ssp, tmp, "--no-figures", csv_name="ssp.csv")
    assert packed == ours, "master run gives other trajectories on the packed archive"
    report(f"master: system.ssd and the packed {ssp.name} give identical CSVs ({len(ours) - 1} columns, {len(ours['time'])} rows)")
    time = np.array([float(x) for x in ours["time"]])
    tip = np.array([float(x) for x in ours[f"{COMPONENT}.{VARIABLE}"]])
    assert len(time) == STEPS + 1
    return {"time": time, "tip": tip, "forms": {"SSP folder of system.ssd": ssp_folder(SYSTEM, tmp / "folder"), "packed .ssp": ssp}}


def lagged(ours, theirs, lag):
    """max |theirs(t_(n+lag)) - ours(t_n)| / max |ours| and the number of points compared;
    theirs[k] is the value at t_(k+1)."""
    n = len(theirs)
    j = np.arange(max(0, 1 - lag), n + 1 - lag)
    d = theirs[j + lag - 1] - ours[j]
    return np.max(np.abs(d)) / np.max(np.abs(ours)), len(j)


def check(tool, form, case, time, tip):
    assert len(tip) == STEPS
    assert np.max(np.abs(time - case["time"][1:])) <= 1e-12, "communication points"
    err, points = lagged(case["tip"], tip, 1)
    others = {lag: lagged(case["tip"], tip, lag)[0] for lag in (0, 2)}
    report(f"{tool} on the {form}: {COMPONENT}.{VARIABLE} vs our master one step later: max |difference| / max |tip| = {err:.2e} over {points} points (no lag: {others[0]:.2e}, two steps: {others[2]:.2e})")
    assert err <= TOL
    # The lag is one step exactly: the gust response makes any other shift plain.
    assert min(others.values()) > 1e-3


def libcosim(path):
    """libcosim's fixed-step (Jacobi) run of the system at `path`: (times [s], tip_dz) after
    each step."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(str(path), step_size=round(STEP * 1e9))
    k = ex.slave_index_from_instance_name(COMPONENT)
    vr = next(v.reference for v in ex.slave_variables(k) if v.name.decode() == VARIABLE)
    observer = CosimObserver.create_time_series()
    ex.add_observer(observer)
    assert observer.start_time_series(k, vr, CosimVariableType.REAL)
    assert ex.simulate_until(round(STOP * 1e9))
    # From step 1: libcosimpy takes a sample of step number 0 for an unfilled slot.
    t_ns, steps, values = observer.time_series_real_samples(k, vr, from_step=1, sample_count=STEPS)
    assert list(steps) == list(range(1, STEPS + 1))
    return np.array(t_ns) * 1e-9, np.array(values)


def ecos(path):
    """ecos's fixed-step (Jacobi) run of the system at `path`: (times [s], tip_dz) after each
    step."""
    from ecospy import EcosSimulation

    sim = EcosSimulation(step_size=STEP, ssp_path=str(path))
    try:
        assert sim.init()
        time, tip = [], []
        for _ in range(STEPS):
            time.append(sim.step())
            tip.append(sim.get_real(f"{COMPONENT}::{VARIABLE}"))
        sim.terminate()
    finally:
        sim.free()
    return np.array(time), np.array(tip)


@pytest.mark.parametrize("tool,run", [("libcosim", libcosim), ("ecos", ecos)])
def test_another_master_gives_our_tip_history_one_step_later(case, tool, run):
    results = {}
    for form, path in case["forms"].items():
        time, tip = run(path)
        check(tool, form, case, time, tip)
        results[form] = tip
    folder, archive = results.values()
    assert np.array_equal(folder, archive), f"{tool}: the archive and the folder differ"

"""The structural unit through FMPy: it validates, and with constant loads FMPy's run stays at
the static deflection the in-process library gives."""
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import RELEASE, LogRecorder, fmu_path

GRID = [(i, j) for i in range(1, 7) for j in range(1, 25)]


def reference(fz):
    exe = RELEASE / "struct_reference"
    if not exe.exists():
        pytest.fail(f"{exe} is missing: run `cargo build --release -p gust-uq-tests`")
    tip, se, mass = map(float, subprocess.run([str(exe), str(fz)], capture_output=True, text=True, check=True).stdout.split())
    return tip, se, mass


def test_fmpy_validate_finds_no_problem():
    assert validate_fmu(str(fmu_path("gust_struct"))) == []


def test_constant_loads_hold_the_static_deflection_of_the_library():
    fz = 100.0
    tip, se, mass = reference(fz)
    start = {f"Fz[{i},{j}]": fz for i, j in GRID}
    res = simulate_fmu(str(fmu_path("gust_struct")), stop_time=0.2, output_interval=0.01, start_values=start,
                       output=["tip_dz", "strain_energy", "kinetic_energy", "mass"])
    assert tip > 0.0
    assert np.max(np.abs(res["tip_dz"] - tip)) <= 1e-9 * tip
    assert np.max(np.abs(res["strain_energy"] - se)) <= 1e-9 * se
    assert np.max(np.abs(res["kinetic_energy"])) <= 1e-9 * se
    assert res["mass"][-1] == pytest.approx(mass, rel=1e-15)


@pytest.mark.parametrize("name,value", [("box.skin_thickness", 0.0), ("material.E", -1.0), ("box.ribs", 0)])
def test_non_physical_parameters_are_refused_with_the_reason_logged(name, value):
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("gust_struct")), stop_time=0.02, start_values={name: value}, logger=log)
    assert name in log.text(), log.messages


def test_a_nan_load_is_refused_with_the_panel_named():
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("gust_struct")), stop_time=0.02, start_values={"Fz[2,3]": float("nan")}, logger=log,
                     validate=False)
    assert "Fz[2,3]" in log.text(), log.messages


def test_a_step_size_other_than_time_step_is_refused():
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("gust_struct")), stop_time=0.1, output_interval=0.02, logger=log)
    assert "time_step" in log.text(), log.messages

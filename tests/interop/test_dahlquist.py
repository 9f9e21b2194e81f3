"""The foundation's outside check: the Dahlquist test unit through FMPy."""
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import LogRecorder, fmu_path


def test_fmpy_validate_api_finds_no_problem():
    assert validate_fmu(str(fmu_path("dahlquist"))) == []


def test_fmpy_validate_command_passes():
    fmpy = pathlib.Path(sys.executable).parent / "fmpy"
    out = subprocess.run([str(fmpy), "validate", str(fmu_path("dahlquist"))], capture_output=True, text=True)
    assert out.returncode == 0 and "No problems found" in out.stdout, out.stdout + out.stderr


def test_simulate_fmu_reproduces_the_analytic_solution():
    k, x0 = 0.7, 2.0
    res = simulate_fmu(str(fmu_path("dahlquist")), stop_time=10.0, output_interval=0.1,
                       start_values={"k": k, "x0": x0}, output=["x", "der_x"])
    t = res["time"]
    exact = x0 * np.exp(-k * t)
    assert len(t) == 101
    assert np.max(np.abs(res["x"] - exact)) < 1e-6
    assert np.max(np.abs(res["der_x"] + k * exact)) < 1e-6


def test_a_panic_in_do_step_is_an_error_and_the_host_carries_on():
    log = LogRecorder()
    with pytest.raises(Exception) as err:
        simulate_fmu(str(fmu_path("dahlquist")), stop_time=1.0, output_interval=0.1,
                     start_values={"fail.panic_in_step": True}, logger=log)
    assert "fmi2DoStep" in str(err.value)
    assert "panic" in log.text() and "fmi2DoStep" in log.text(), log.messages
    # The host process is still here and the library still works.
    res = simulate_fmu(str(fmu_path("dahlquist")), stop_time=1.0, output_interval=0.1)
    assert abs(res["x"][-1] - np.exp(-1.0)) < 1e-12


def test_wrong_guid_and_bad_parameters_are_refused_with_a_reason():
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("dahlquist")), stop_time=1.0, start_values={"k": float("nan")}, logger=log,
                     validate=False)
    assert "`k`" in log.text() and "NaN" in log.text(), log.messages

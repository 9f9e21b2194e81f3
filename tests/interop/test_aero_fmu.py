"""The aerodynamic unit through FMPy: it validates, and FMPy's run gives the loads of the
in-process library to 1e-12."""
import csv
import io
import subprocess

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import RELEASE, LogRecorder, fmu_path


def reference(v_inf, l_g, v_p, stop=1.0, step=0.01, tangents=False):
    exe = RELEASE / "aero_reference"
    if not exe.exists():
        pytest.fail(f"{exe} is missing: run `cargo build --release -p gust-uq-tests`")
    out = subprocess.run([str(exe), str(v_inf), str(l_g), str(v_p), str(stop), str(step), "1" if tangents else "0"],
                         capture_output=True, text=True, check=True).stdout
    rows = list(csv.reader(io.StringIO(out)))
    return rows[0], np.array(rows[1:], dtype=float)


def test_fmpy_validate_finds_no_problem():
    assert validate_fmu(str(fmu_path("gust_aero"))) == []


@pytest.mark.parametrize("point", [(50.0, 6.0, 10.0), (42.0, 7.5, 13.0)])
def test_fmpy_run_equals_the_in_process_library(point):
    v_inf, l_g, v_p = point
    names, ref = reference(v_inf, l_g, v_p)
    outputs = names[1:]
    res = simulate_fmu(str(fmu_path("gust_aero")), stop_time=1.0, output_interval=0.01,
                       start_values={"V_inf": v_inf, "gust_length": l_g, "gust_peak": v_p}, output=outputs)
    assert len(res) == len(ref)
    assert np.allclose(res["time"], ref[:, 0], rtol=0, atol=1e-12)
    for k, name in enumerate(outputs, start=1):
        scale = max(1.0, np.max(np.abs(ref[:, k])))
        err = np.max(np.abs(res[name] - ref[:, k])) / scale
        assert err <= 1e-12, f"{name}: relative difference {err:.3e}"


def test_tangent_channels_equal_the_library():
    names, ref = reference(50.0, 6.0, 10.0, stop=0.3, tangents=True)
    outputs = [n for n in names if n.startswith("tangent[")]
    res = simulate_fmu(str(fmu_path("gust_aero")), stop_time=0.3, output_interval=0.01,
                       start_values={"tangents": True}, output=outputs)
    for name in outputs:
        k = names.index(name)
        assert np.max(np.abs(res[name] - ref[:, k])) <= 1e-12 * max(1.0, np.max(np.abs(ref[:, k]))), name


@pytest.mark.parametrize("name,value", [("V_inf", 0.0), ("V_inf", -5.0), ("gust_length", 0.0), ("rho", -1.0)])
def test_non_physical_parameters_are_refused_with_the_reason_logged(name, value):
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("gust_aero")), stop_time=0.1, start_values={name: value}, logger=log)
    assert f"`{name}`" in log.text(), log.messages


def test_a_refined_lattice_sums_its_loads_onto_the_load_grid():
    fz = [f"Fz[{i},{j}]" for i in range(1, 7) for j in range(1, 25)]
    runs = {}
    for refine, dt in [(1, 0.005), (2, 0.0025)]:
        res = simulate_fmu(str(fmu_path("gust_aero")), stop_time=0.2, output_interval=0.01,
                           start_values={"lattice.refine": refine, "time_step": dt, "wake_rows": 80 * refine},
                           output=["lift", *fz])
        total = sum(res[n] for n in fz)
        # At alpha = 0 the lift is the sum of the vertical panel forces, on either lattice.
        assert np.max(np.abs(total - res["lift"])) <= 1e-9 * np.max(np.abs(res["lift"]))
        runs[refine] = res["lift"]
    # The finer lattice is a different discretisation of the same wing: close, not equal.
    rel = np.max(np.abs(runs[2] - runs[1])) / np.max(np.abs(runs[1]))
    assert 1e-6 < rel < 0.1, rel

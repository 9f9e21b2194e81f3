"""The FMI 3.0 archives (`<id>.fmi3.fmu`) checked with FMPy's FMI 3.0 support.

- FMPy validates every 3.0 unit and fixture.
- simulate_fmu of each 3.0 unit gives exactly the numbers of its 2.0 archive (same model
  code, same library): the aerodynamic unit alone, the structural units under constant
  loads set as the start value of the `Fz` array (2.0: the 144 scalars `Fz[i,j]`).
- The Dahlquist fixture's 3.0 trajectory against x0 exp(-k t).
- The terminating fixture (`terminate_at`) ends FMPy's 3.0 run where the 2.0 run ends.
- A state saved, serialized and restored through FMU3Slave replays the same outputs.
"""
import shutil

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu

from conftest import FMU_DIR, fmu_path

UNITS = ["gust_aero", "gust_struct", "gust_beam"]
FIXTURES = ["alltypes", "crasher", "dahlquist", "gain", "resource_table", "sink", "source"]
GRID = [(i, j) for i in range(1, 7) for j in range(1, 25)]


def fmi3_path(identifier):
    path = FMU_DIR / f"{identifier}.fmi3.fmu"
    if not path.exists():
        pytest.fail(f"{path} is missing: run `cargo xtask package --fixtures` first")
    return path


@pytest.mark.parametrize("identifier", UNITS + FIXTURES)
def test_fmpy_validates_the_fmi3_archive(identifier):
    assert validate_fmu(str(fmi3_path(identifier))) == []


def test_the_load_grids_are_arrays_and_value_references_are_unique():
    md = read_model_description(str(fmi3_path("gust_struct")))
    assert md.fmiVersion == "3.0"
    by_name = {v.name: v for v in md.modelVariables}
    for name in ["Fx", "Fy", "Fz", "ux", "uy", "uz", "tangent[1].Fz", "tangent[3].Fx"]:
        assert by_name[name].shape == (6, 24), name
    assert "Fz[1,1]" not in by_name
    vrs = [v.valueReference for v in md.modelVariables]
    assert len(vrs) == len(set(vrs))
    md2 = read_model_description(str(fmu_path("gust_struct")))
    arrays = sum(1 for v in md.modelVariables if v.shape)
    assert len(md2.modelVariables) == len(md.modelVariables) - 1 - arrays + 144 * arrays


# unit: (2.0 start values, 3.0 start values, outputs, stop time)
CASES = {
    "gust_aero": ({"V_inf": 42.0, "gust_peak": 13.0}, {"V_inf": 42.0, "gust_peak": 13.0},
                  ["lift", "CL", "root_bending_moment"], 0.3),
    "gust_struct": ({f"Fz[{i},{j}]": 100.0 for i, j in GRID}, {"Fz": [100.0] * 144},
                    ["tip_dz", "strain_energy", "kinetic_energy"], 0.1),
    "gust_beam": ({f"Fz[{i},{j}]": 100.0 for i, j in GRID}, {"Fz": [100.0] * 144},
                  ["tip_dz", "strain_energy", "kinetic_energy"], 0.1),
}


@pytest.mark.parametrize("identifier", UNITS)
def test_simulate_fmu_of_the_fmi3_unit_equals_the_fmi2_unit(identifier):
    start2, start3, outputs, stop = CASES[identifier]
    kw = dict(stop_time=stop, output_interval=0.01, output=outputs)
    r2 = simulate_fmu(str(fmu_path(identifier)), start_values=start2, **kw)
    r3 = simulate_fmu(str(fmi3_path(identifier)), start_values=start3, **kw)
    assert len(r2) == len(r3) == round(stop / 0.01) + 1
    assert np.array_equal(r2["time"], r3["time"])
    for name in outputs:
        assert np.max(np.abs(r2[name])) > 0.0 or name == "kinetic_energy", f"{name} is zero: proves nothing"
        diff = np.max(np.abs(r2[name] - r3[name]))
        print(f"{identifier}.{name}: max |FMI 3.0 - FMI 2.0| = {diff} over {len(r2)} points")
        assert diff == 0.0, f"{name}: {diff}"


def test_dahlquist_fmi3_follows_the_analytic_solution():
    res = simulate_fmu(str(fmi3_path("dahlquist")), stop_time=10.0, output_interval=0.1,
                       start_values={"k": 0.7, "x0": 2.0}, output=["x", "der_x"])
    exact = 2.0 * np.exp(-0.7 * res["time"])
    err = np.max(np.abs(res["x"] - exact) / exact)
    print(f"dahlquist FMI 3.0: max relative error {err:.2e} over {len(res)} points")
    assert err <= 1e-12
    assert np.max(np.abs(res["der_x"] + 0.7 * res["x"])) <= 1e-15


def test_a_terminating_fixture_ends_the_fmi3_run_where_the_fmi2_run_ends():
    kw = dict(stop_time=1.0, output_interval=0.1, start_values={"terminate_at": 0.5}, output=["x"])
    r2 = simulate_fmu(str(fmu_path("dahlquist")), **kw)
    r3 = simulate_fmu(str(fmi3_path("dahlquist")), early_return_allowed=True, **kw)
    # FMPy's 2.0 loop samples once more at fmi2LastSuccessfulTime, repeating the last point.
    t2, x2 = r2["time"], r2["x"]
    if t2[-1] == t2[-2]:
        t2, x2 = t2[:-1], x2[:-1]
    t3, x3 = r3["time"], r3["x"]
    if t3[-1] == t3[-2]:
        t3, x3 = t3[:-1], x3[:-1]
    assert t3[-1] == pytest.approx(0.5, abs=1e-12)
    assert np.array_equal(t2, t3) and np.array_equal(x2, x3), (t2, t3)
    print(f"terminate_at = 0.5 s: FMI 2.0 and 3.0 runs both end at t = {t3[-1]} s")


def test_fmi3_state_roundtrip_through_fmu3slave_replays_the_outputs():
    path = fmi3_path("gust_struct")
    md = read_model_description(str(path))
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzipped = extract(str(path))
    h = 0.01

    def make(name):
        fmu = FMU3Slave(guid=md.guid, unzipDirectory=unzipped,
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        fmu.instantiate()
        return fmu

    def steps(fmu, first, last):
        out = []
        for n in range(first, last):
            fmu.setFloat64([vr["Fz"]], [20.0] * 144)
            fmu.doStep(currentCommunicationPoint=n * h, communicationStepSize=h)
            out.append(fmu.getFloat64([vr["tip_dz"], vr["strain_energy"], vr["uz"]], nValues=2 + 144))
        return np.array(out)

    try:
        a = make("a")
        a.enterInitializationMode(startTime=0.0, stopTime=1.0)
        a.setFloat64([vr["Fz"]], [20.0] * 144)
        a.exitInitializationMode()
        steps(a, 0, 20)
        state = a.getFMUState()
        serialized = a.serializeFMUState(state)
        first = steps(a, 20, 50)
        a.setFMUState(state)
        again = steps(a, 20, 50)
        a.freeFMUState(state)
        assert not np.array_equal(first[0], first[-1]), "outputs constant: the check proves nothing"
        assert np.array_equal(first, again)

        b = make("b")
        restored = b.deserializeFMUState(serialized)
        b.setFMUState(restored)
        b.freeFMUState(restored)
        fresh = steps(b, 20, 50)
        assert np.array_equal(first, fresh), np.max(np.abs(first - fresh))
        print(f"gust_struct FMI 3.0: state of {len(serialized)} bytes replays {len(first)} steps identically")
        for f in (a, b):
            f.terminate()
            f.freeInstance()
    finally:
        shutil.rmtree(unzipped, ignore_errors=True)

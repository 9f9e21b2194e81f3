"""FMU state and the end of a simulation, checked with FMPy.

- Each unit (aerodynamics, shell, beam): the state saved at t = 0.3 s with fmi2GetFMUstate,
  the run continued to 1 s, the state set back and the run continued again gives the same
  outputs; serialized with fmi2SerializeFMUstate and deserialized into a fresh instance it
  gives them too.
- A unit that ends the simulation (the Dahlquist fixture with `terminate_at`): FMPy's
  simulate_fmu and our master end at the same time with the same trajectory.
"""
import csv
import shutil
import subprocess
import tempfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from conftest import RELEASE, fmu_path

H = 0.01

CASES = {
    # unit: (inputs set to a constant load [N], outputs recorded)
    "gust_aero": ("", ["Fz[1,1]", "Fz[6,24]", "Fx[3,12]"]),
    "gust_struct": ("Fz[", ["tip_dz", "strain_energy", "uz[6,24]"]),
    "gust_beam": ("Fz[", ["tip_dz", "kinetic_energy", "uz[6,24]"]),
}


class Unit:
    """One unit under FMPy's FMU2Slave, its loads held constant."""

    def __init__(self, identifier, loaded, recorded):
        path = fmu_path(identifier)
        self.md = read_model_description(str(path))
        self.dir = extract(str(path))
        vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.inputs = [r for n, r in vr.items() if loaded and n.startswith(loaded)]
        self.outputs = [vr[n] for n in recorded]
        assert self.md.coSimulation.canGetAndSetFMUstate
        assert self.md.coSimulation.canSerializeFMUstate

    def start(self, name):
        fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                        modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        fmu.instantiate()
        fmu.setupExperiment(startTime=0.0, stopTime=1.0)
        fmu.enterInitializationMode()
        self.set_inputs(fmu)
        fmu.exitInitializationMode()
        return fmu

    def set_inputs(self, fmu):
        if self.inputs:
            fmu.setReal(self.inputs, [20.0] * len(self.inputs))

    def steps(self, fmu, first, last):
        out = []
        for n in range(first, last):
            self.set_inputs(fmu)
            fmu.doStep(currentCommunicationPoint=n * H, communicationStepSize=H)
            out.append(fmu.getReal(self.outputs))
        return np.array(out)

    def close(self):
        shutil.rmtree(self.dir, ignore_errors=True)


@pytest.mark.parametrize("identifier", sorted(CASES))
def test_a_state_saved_at_0_3_s_replays_the_run_to_1_s(identifier):
    unit = Unit(identifier, *CASES[identifier])
    try:
        a = unit.start("a")
        unit.steps(a, 0, 30)
        state = a.getFMUstate()
        serialized = a.serializeFMUstate(state)
        first = unit.steps(a, 30, 100)
        a.setFMUstate(state)
        again = unit.steps(a, 30, 100)
        a.freeFMUstate(state)
        assert not np.array_equal(first[0], first[-1]), "outputs constant: the check proves nothing"
        assert np.array_equal(first, again), f"max difference {np.max(np.abs(first - again))}"

        b = FMU2Slave(guid=unit.md.guid, unzipDirectory=unit.dir,
                      modelIdentifier=unit.md.coSimulation.modelIdentifier, instanceName="b")
        b.instantiate()
        b.setupExperiment(startTime=0.0, stopTime=1.0)
        restored = b.deSerializeFMUstate(serialized)
        b.setFMUstate(restored)
        b.freeFMUstate(restored)
        fresh = unit.steps(b, 30, 100)
        assert np.array_equal(first, fresh), f"max difference {np.max(np.abs(first - fresh))}"
        print(f"{identifier}: state of {len(serialized)} bytes; {len(first)} steps replayed identically "
              f"in place and in a fresh instance")
        for f in (a, b):
            f.terminate()
            f.freeInstance()
    finally:
        unit.close()


def master_csv(args):
    master = RELEASE / "master"
    if not master.exists():
        pytest.fail(f"{master} is missing: build it with `cargo build --release -p master`")
    with tempfile.TemporaryDirectory() as d:
        out = f"{d}/run.csv"
        run = subprocess.run([str(master), "run", *args, "--quiet", "--no-figures", "--out", out],
                             capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        with open(out) as f:
            rows = list(csv.DictReader(f))
    return run.stdout + run.stderr, rows


def test_a_terminating_unit_ends_the_run_where_fmpy_ends_it():
    dahlquist = str(fmu_path("dahlquist"))
    res = simulate_fmu(dahlquist, stop_time=1.0, output_interval=0.1,
                       start_values={"terminate_at": 0.5}, output=["x"])
    text, rows = master_csv([dahlquist, "--stop", "1", "--step", "0.1",
                             "--set", "dahlquist.terminate_at=0.5", "--record", "dahlquist.x"])
    ours_t = np.array([float(r["time"]) for r in rows])
    ours_x = np.array([float(r["dahlquist.x"]) for r in rows])
    # FMPy samples the outputs once more at fmi2LastSuccessfulTime after the discarded step,
    # which repeats the last communication point; that row is the same point again.
    t, x = res["time"], res["x"]
    if len(t) > 1 and t[-1] == t[-2]:
        assert x[-1] == x[-2]
        t, x = t[:-1], x[:-1]
    assert ours_t[-1] == pytest.approx(0.5, abs=1e-12), text
    assert np.array_equal(np.round(ours_t, 12), np.round(t, 12)), (ours_t, t)
    assert np.max(np.abs(ours_x - x)) == 0.0
    assert "dahlquist" in text and "0.5" in text, text
    print(f"terminate_at = 0.5 s: both end at t = {t[-1]} s after {len(t) - 1} steps, "
          f"max |x_master - x_fmpy| = {np.max(np.abs(ours_x - x))}")

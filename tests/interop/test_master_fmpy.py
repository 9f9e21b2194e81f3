"""The master against FMPy: `master run` (the release binary) and `fmpy.simulate_fmu` on the
same packaged fixture FMUs, same parameters, same communication step, give the same
trajectories to 1e-12.

Run `cargo xtask package --fixtures` (the FMUs) and `cargo build --release -p master` (the
binary) first; tests/run.sh does both.
"""
import math
import subprocess

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import FMU2Slave

from conftest import fmu_path, master_binary, run_master

TOL = 1e-12


def compare(master_cols, prefix, fmpy_result, names):
    t_master = np.array([float(x) for x in master_cols["time"]])
    assert len(t_master) == len(fmpy_result["time"])
    assert np.max(np.abs(t_master - fmpy_result["time"])) <= TOL
    for name in names:
        ours = np.array([float(x) for x in master_cols[f"{prefix}.{name}"]])
        theirs = np.asarray(fmpy_result[name], dtype=float)
        assert np.max(np.abs(ours - theirs)) <= TOL, (name, ours, theirs)


def test_all_four_types_match_fmpy(tmp_path):
    fmu = fmu_path("alltypes")
    values = {"p_real": 1.25, "p_int": -4, "p_bool": True, "u_real": 3.5, "u_int": 6, "u_bool": False}
    sets = [f"--set=alltypes.{k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in values.items()]
    ours = run_master(fmu, tmp_path, "--stop", 1.0, "--step", 0.05, *sets)
    outputs = ["y_real", "y_int", "y_bool", "time_out"]
    theirs = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.05, start_values=values, output=outputs)
    assert len(theirs) == 21
    compare(ours, "alltypes", theirs, outputs)
    # y_int really moves (p_int u_int + steps) and y_bool really alternates.
    assert ours["alltypes.y_int"][0] == "-24" and ours["alltypes.y_int"][-1] == "-4"
    assert set(ours["alltypes.y_bool"]) == {"0", "1"}


def test_string_outputs_match_an_fmpy_stepping_loop(tmp_path):
    """simulate_fmu records no String variables, so FMPy's FMU2Slave is stepped by hand."""
    fmu = fmu_path("alltypes")
    h, n = 0.1, 10
    ours = run_master(fmu, tmp_path, "--stop", 1.0, "--step", h, "--set", "alltypes.p_str=left, right", "--set", 'alltypes.u_str=say "hi"')
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(fmu)), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName="alltypes")
    slave.instantiate()
    slave.setupExperiment(startTime=0.0, stopTime=1.0)
    slave.setString([vr["p_str"], vr["u_str"]], ["left, right", 'say "hi"'])
    slave.enterInitializationMode()
    slave.exitInitializationMode()
    theirs = [slave.getString([vr["y_str"]])[0].decode()]
    for k in range(n):
        slave.doStep(currentCommunicationPoint=k * h, communicationStepSize=h)
        theirs.append(slave.getString([vr["y_str"]])[0].decode())
    slave.terminate()
    slave.freeInstance()
    assert ours["alltypes.y_str"] == theirs
    assert theirs[-1] == 'left, right/say "hi"/10'


def test_the_feedthrough_gain_matches_fmpy(tmp_path):
    fmu = fmu_path("gain")
    ours = run_master(fmu, tmp_path, "--stop", 0.5, "--step", 0.01, "--set", "gain.k=-2.75", "--set", "gain.u=0.3")
    theirs = simulate_fmu(str(fmu), stop_time=0.5, output_interval=0.01, start_values={"k": -2.75, "u": 0.3}, output=["y"])
    compare(ours, "gain", theirs, ["y"])
    assert abs(float(ours["gain.y"][-1]) + 2.75 * 0.3) <= TOL


def test_the_resource_reader_matches_fmpy(tmp_path):
    fmu = fmu_path("resource_table")
    ours = run_master(fmu, tmp_path, "--stop", 2.0, "--step", 0.05, "--set", "resource_table.scale=1.5")
    outputs = ["w", "rows"]
    theirs = simulate_fmu(str(fmu), stop_time=2.0, output_interval=0.05, start_values={"scale": 1.5}, output=outputs)
    compare(ours, "resource_table", theirs, outputs)
    assert ours["resource_table.rows"][0] == "6"
    assert ours["resource_table.title"][0] == "vertical gust speed profile (test fixture)"
    assert abs(float(ours["resource_table.w"][-1]) - 1.5 * 0.25) <= TOL  # held after the last row


def test_source_and_dahlquist_match_fmpy_from_an_ssd(tmp_path):
    """The same FMUs run from a one-component SSD with an .ssv parameter file."""
    src = fmu_path("source")
    (tmp_path / "params.ssv").write_text(
        '<?xml version="1.0"?>\n<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
        'version="1.0" name="p"><ssv:Parameters><ssv:Parameter name="a"><ssv:Real value="0.7"/></ssv:Parameter>'
        '</ssv:Parameters></ssv:ParameterSet>\n')
    (tmp_path / "one.ssd").write_text(
        '<?xml version="1.0"?>\n<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
        'version="1.0" name="one"><ssd:System name="one"><ssd:Elements>'
        f'<ssd:Component name="s" source="{src.as_uri()}"><ssd:ParameterBindings>'
        '<ssd:ParameterBinding source="params.ssv"/></ssd:ParameterBindings></ssd:Component>'
        '</ssd:Elements></ssd:System><ssd:DefaultExperiment startTime="0" stopTime="3"/></ssd:SystemStructureDescription>\n')
    ours = run_master(tmp_path / "one.ssd", tmp_path, "--step", 0.1)
    theirs = simulate_fmu(str(src), stop_time=3.0, output_interval=0.1, start_values={"a": 0.7}, output=["y", "count"])
    compare(ours, "s", theirs, ["y", "count"])

    dq = fmu_path("dahlquist")
    ours = run_master(dq, tmp_path, "--stop", 10, "--step", 0.1, "--set", "dahlquist.k=0.7", "--set", "dahlquist.x0=2")
    theirs = simulate_fmu(str(dq), stop_time=10.0, output_interval=0.1, start_values={"k": 0.7, "x0": 2.0}, output=["x", "der_x"])
    compare(ours, "dahlquist", theirs, ["x", "der_x"])
    assert abs(float(ours["dahlquist.x"][-1]) - 2.0 * math.exp(-7.0)) < 1e-12


def test_master_validate_and_inspect_agree_with_fmpy(tmp_path):
    fmu = fmu_path("alltypes")
    done = subprocess.run([str(master_binary()), "validate", str(fmu)], capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    done = subprocess.run([str(master_binary()), "inspect", str(fmu)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    md = read_model_description(str(fmu))
    assert md.guid in done.stdout
    for v in md.modelVariables:
        assert v.name in done.stdout
    bad = tmp_path / "bad.fmu"
    bad.write_bytes(b"not a zip")
    done = subprocess.run([str(master_binary()), "validate", str(bad)], capture_output=True, text=True)
    assert done.returncode != 0 and "bad.fmu" in done.stderr

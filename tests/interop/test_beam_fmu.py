"""The box-beam unit through FMPy: it validates, with constant loads FMPy's run stays at the
static deflection the in-process library gives, it declares every variable of gust_struct that
the coupling uses (so a system file swaps the two by one line), and it refuses bad input with the
thing named."""
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import ROOT, LogRecorder, fmu_path

GRID = [(i, j) for i in range(1, 7) for j in range(1, 25)]
EXAMPLE = ROOT / "target" / "release" / "examples" / "beam_reference"


def reference(fz):
    if not EXAMPLE.exists():
        pytest.fail(f"{EXAMPLE} is missing: run `cargo build --release -p fmu-beam --example beam_reference`")
    out = subprocess.run([str(EXAMPLE), str(fz)], capture_output=True, text=True, check=True).stdout
    tip, se, mass = map(float, out.split())
    return tip, se, mass


def test_fmpy_validate_finds_no_problem():
    assert validate_fmu(str(fmu_path("gust_beam"))) == []


def test_constant_loads_hold_the_static_deflection_of_the_library():
    fz = 100.0
    tip, se, mass = reference(fz)
    start = {f"Fz[{i},{j}]": fz for i, j in GRID}
    res = simulate_fmu(str(fmu_path("gust_beam")), stop_time=0.2, output_interval=0.01, start_values=start,
                       output=["tip_dz", "strain_energy", "kinetic_energy", "mass", "uz[6,24]"])
    assert tip > 0.0
    assert np.max(np.abs(res["tip_dz"] - tip)) <= 1e-9 * tip
    assert np.max(np.abs(res["strain_energy"] - se)) <= 1e-9 * se
    assert np.max(np.abs(res["kinetic_energy"])) <= 1e-9 * se
    assert res["mass"][-1] == pytest.approx(mass, rel=1e-15)
    assert res["uz[6,24]"][-1] > 0.0


def coupling_variables(md):
    """The variables of a structural unit that the coupling and the UQ layer use: every input,
    the scalar outputs and their tangents, the load-point displacements, and the parameters
    set in system files."""
    outputs = {"tip_dz", "strain_energy", "kinetic_energy", "root_bending_moment", "mass"}
    params = ("wing.", "box.", "material.", "mesh.")
    named = {"rayleigh_alpha", "rayleigh_beta", "start_at_rest", "time_step", "tangents"}
    # The shell's own model options, which the beam has no counterpart of (as in
    # tests/tests/beam_interface.rs).
    shell_only = {"box.contour"}
    keep = {}
    for v in md.modelVariables:
        if v.name in shell_only:
            continue
        if (v.causality == "input" or v.name in outputs or v.name in named or v.name.startswith(params)
                or v.name.startswith(("ux[", "uy[", "uz[")) or (v.name.startswith("tangent[") and v.causality == "output")):
            keep[v.name] = v
    return keep


def test_the_beam_declares_every_coupling_variable_of_gust_struct():
    shell = read_model_description(str(fmu_path("gust_struct")))
    beam = read_model_description(str(fmu_path("gust_beam")))
    assert beam.coSimulation.modelIdentifier == "gust_beam"
    want = coupling_variables(shell)
    have = {v.name: v for v in beam.modelVariables}
    missing = sorted(set(want) - set(have))
    assert missing == [], missing
    for name, s in want.items():
        b = have[name]
        assert (b.type, b.causality, b.variability, b.unit) == (s.type, s.causality, s.variability, s.unit), name
        assert b.start == s.start, name
    n_inputs = sum(1 for v in want.values() if v.causality == "input")
    assert n_inputs == 4 * 3 * 144
    assert "beam.elements" in have


def test_tangent_channels_follow_the_load_direction():
    # Linear structure: a tangent direction equal to the loads gives tangents equal to the outputs.
    fz = 100.0
    tip, se, _ = reference(fz)
    start = {f"Fz[{i},{j}]": fz for i, j in GRID}
    start.update({f"tangent[2].Fz[{i},{j}]": fz for i, j in GRID})
    start["tangents"] = True
    res = simulate_fmu(str(fmu_path("gust_beam")), stop_time=0.05, output_interval=0.01, start_values=start,
                       output=["tip_dz", "tangent[2].tip_dz", "tangent[2].strain_energy", "tangent[1].tip_dz"])
    assert np.max(np.abs(res["tangent[2].tip_dz"] - tip)) <= 1e-9 * tip
    assert np.max(np.abs(res["tangent[2].strain_energy"] - 2.0 * se)) <= 1e-9 * se
    assert np.max(np.abs(res["tangent[1].tip_dz"])) == 0.0


@pytest.mark.parametrize("name,value", [("box.skin_thickness", 0.0), ("material.E", -1.0), ("box.ribs", 0),
                                        ("beam.elements", 0), ("rayleigh_beta", -1.0)])
def test_non_physical_parameters_are_refused_with_the_reason_logged(name, value):
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("gust_beam")), stop_time=0.02, start_values={name: value}, logger=log)
    assert name in log.text(), log.messages


def test_a_nan_load_is_refused_with_the_panel_named():
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("gust_beam")), stop_time=0.02, start_values={"Fz[2,3]": float("nan")}, logger=log,
                     validate=False)
    assert "Fz[2,3]" in log.text(), log.messages


def test_a_step_size_other_than_time_step_is_refused():
    log = LogRecorder()
    with pytest.raises(Exception):
        simulate_fmu(str(fmu_path("gust_beam")), stop_time=0.1, output_interval=0.02, logger=log)
    assert "time_step" in log.text(), log.messages


def test_swapping_the_unit_keeps_the_static_tip_deflection_within_10_percent():
    # The same start values (only names both units declare) for the shell and the beam unit.
    start = {f"Fz[{i},{j}]": 100.0 for i, j in GRID}
    tips = {}
    for unit in ("gust_struct", "gust_beam"):
        res = simulate_fmu(str(fmu_path(unit)), stop_time=0.02, output_interval=0.01, start_values=start,
                           output=["tip_dz", "root_bending_moment"])
        tips[unit] = (res["tip_dz"][-1], res["root_bending_moment"][-1])
    (ts, ms), (tb, mb) = tips["gust_struct"], tips["gust_beam"]
    assert abs(tb / ts - 1.0) < 0.10, tips
    assert mb == pytest.approx(ms, rel=1e-9)

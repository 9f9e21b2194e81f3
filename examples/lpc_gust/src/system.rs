//! The SSP 1.0 system files of the case (SSP 1.0 standard, sections 5.3-5.4), generated here
//! so that the 432 load connections (and 1728 with tangents) are written without a typo, and
//! checked in so that users can read and edit them. Two cases, each in its own folder:
//!
//! - the baseline (`examples/lpc_gust/`): `system.ssd` (loads only), `system_gradients.ssd`
//!   (loads and the three tangent channels, tangents on in both units), `wing.ssv` (the
//!   geometry, bound to both units: set in one place) and `flight.ssv` (flight and gust of
//!   the nominal point, bound to the aerodynamic unit);
//! - the paper case (`examples/lpc_gust/paper/`, [`Setup::paper`]): the same files with its
//!   setup, plus `structure.ssv` (start at rest, rib thickness) bound to the structural unit,
//!   and the strain energy averaged as the companion script does.
//!
//! `system_beam*.ssd` are the same with the box-beam unit, one line apart: to swap the
//! structural unit, change the `source` of the component `struct` (one line).

use crate::numerics::Numerics;
use crate::setup::{Setup, PAPER_STEP, SCRIPT_STEP};
use fmu_aero::GustConvention;
use wing::fmi::{tangent_prefix, LOAD_GRID};
use wing::panel_var;

/// Which connections a system file carries.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variant {
    /// The loads `Fx/Fy/Fz[i,j]`.
    Loads,
    /// The loads and the tangent channels `tangent[k].F*[i,j]`, tangents on in both units.
    Gradients,
    /// The loads between the FMI 3.0 units: three array connections `Fx`, `Fy`, `Fz` (6 x 24
    /// each, docs/design.md section 7.1) instead of 432 scalar ones.
    Fmi3,
}

impl Variant {
    /// File name in this folder.
    pub fn file_name(self) -> &'static str {
        match self {
            Variant::Loads => "system.ssd",
            Variant::Gradients => "system_gradients.ssd",
            Variant::Fmi3 => "system_fmi3.ssd",
        }
    }

    /// The archive suffix of the units the file names (`.fmu` FMI 2.0, `.fmi3.fmu`).
    fn archive(self) -> &'static str {
        match self {
            Variant::Fmi3 => "fmi3.fmu",
            _ => "fmu",
        }
    }
}

/// Where the packaged units are, relative to the baseline's folder.
pub const FMU_DIR: &str = "../../target/fmu";

/// A case: a folder of system files for one [`Setup`].
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// Folder relative to `examples/lpc_gust` (`""` for the baseline).
    pub folder: &'static str,
    /// SSD system name.
    pub name: &'static str,
    /// The setup whose parameter values the case's `.ssv` files carry (docs/design.md
    /// section 4).
    pub setup: Setup,
    /// The discretisation the paper case's `.ssv` files carry (the baseline's units run at
    /// their defaults, [`Numerics::baseline`]).
    pub numerics: Numerics,
    /// The communication step \[s\] (the system's `stepSize` and the structure's
    /// `time_step`).
    pub step: f64,
}

impl Case {
    /// The baseline case in `examples/lpc_gust/`.
    pub fn baseline() -> Self {
        Case {
            folder: "",
            name: "lpc_gust",
            setup: Setup::baseline(),
            numerics: Numerics::baseline(),
            step: PAPER_STEP,
        }
    }

    /// The paper case in `examples/lpc_gust/paper/`.
    pub fn paper() -> Self {
        Case {
            folder: "paper",
            name: "lpc_gust_paper",
            setup: Setup::paper(),
            numerics: Numerics::paper(),
            step: PAPER_STEP,
        }
    }

    /// The script case in `examples/lpc_gust/script/` ([`Setup::script`], docs/paper-case.md,
    /// "The script case"): [`Numerics::script`], stepped at the script's 0.005 s.
    pub fn script() -> Self {
        Case {
            folder: "script",
            name: "lpc_gust_script",
            setup: Setup::script(),
            numerics: Numerics::script(),
            step: SCRIPT_STEP,
        }
    }

    /// Where the packaged units are, relative to the case's folder.
    fn fmu_dir(&self) -> String {
        if self.folder.is_empty() {
            FMU_DIR.to_string()
        } else {
            format!("../{FMU_DIR}")
        }
    }

    /// Whether the structural unit gets a parameter file of its own (the paper case).
    fn has_structure_ssv(&self) -> bool {
        !self.folder.is_empty()
    }

    /// The case's system file `file_name` (e.g. `system.ssd`).
    pub fn file(&self, file_name: &str) -> std::path::PathBuf {
        folder().join(self.folder).join(file_name)
    }
}

fn load_names(variant: Variant) -> Vec<String> {
    if variant == Variant::Fmi3 {
        return ["Fx", "Fy", "Fz"].map(String::from).to_vec();
    }
    let (nc, ns) = LOAD_GRID;
    let mut prefixes = vec![String::new()];
    if variant == Variant::Gradients {
        prefixes.extend((0..3).map(tangent_prefix));
    }
    let mut names = Vec::new();
    for p in &prefixes {
        for c in ["Fx", "Fy", "Fz"] {
            for i in 0..nc {
                for j in 0..ns {
                    names.push(format!("{p}{}", panel_var(c, i, j)));
                }
            }
        }
    }
    names
}

/// The outputs of the structural interface (docs/design.md section 3) with their units.
fn struct_outputs(variant: Variant) -> Vec<(String, &'static str)> {
    let scalars = [
        ("tip_dz", "m"),
        ("strain_energy", "J"),
        ("kinetic_energy", "J"),
        ("root_bending_moment", "N.m"),
    ];
    let mut out: Vec<(String, &str)> = scalars.iter().map(|(n, u)| (n.to_string(), *u)).collect();
    out.push(("mass".into(), "kg"));
    if variant == Variant::Fmi3 {
        out.extend(["ux", "uy", "uz"].map(|c| (c.to_string(), "m")));
        return out;
    }
    let (nc, ns) = LOAD_GRID;
    for c in ["ux", "uy", "uz"] {
        for i in 0..nc {
            for j in 0..ns {
                out.push((panel_var(c, i, j), "m"));
            }
        }
    }
    if variant == Variant::Gradients {
        for k in 0..3 {
            out.extend(
                scalars
                    .iter()
                    .map(|(n, u)| (format!("{}{n}", tangent_prefix(k)), *u)),
            );
        }
    }
    out
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('"', "&quot;")
}

/// The structural units this case ships with: the MITC4 shell wing box (the reference) and
/// the box beam (`fmu-beam`), by model identifier.
pub const STRUCTURAL_UNITS: [&str; 2] = ["gust_struct", "gust_beam"];

/// The text of the `.ssd` file of `variant` of `case` with the structural unit `unit` (a
/// model identifier; the shell and beam files differ in the one `source` line).
pub fn ssd(case: &Case, variant: Variant, unit: &str) -> String {
    let names = load_names(variant);
    let fmu_dir = case.fmu_dir();
    let mut s = String::new();
    s.push_str(&format!(r#"<?xml version="1.0" encoding="UTF-8"?>
<!-- Generated by the example write_system of the package lpc-gust (cargo run, see
     examples/lpc_gust/examples/write_system.rs); edit the generator
     (examples/lpc_gust/src/system.rs) or this file by hand. -->
<ssd:SystemStructureDescription version="1.0" name="{name}"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="{name}" description="Lift-Plus-Cruise half wing in a 1-cos gust: vortex-lattice loads to the wing box, one-way, every {step} s">
    <ssd:Elements>
"#, name = case.name, step = case.step));
    let component = |s: &mut String,
                     name: &str,
                     fmu: &str,
                     kind: &str,
                     bindings: &[&str],
                     outputs: &[(String, &str)]| {
        s.push_str(&format!(
            "      <ssd:Component name=\"{name}\" type=\"application/x-fmu-sharedlibrary\"\n"
        ));
        s.push_str(&format!(
            "          source=\"{fmu_dir}/{fmu}.{}\">\n",
            variant.archive()
        ));
        s.push_str("        <ssd:Connectors>\n");
        for n in &names {
            s.push_str(&format!("          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real unit=\"N\"/></ssd:Connector>\n", escape(n)));
        }
        for (n, unit) in outputs {
            s.push_str(&format!("          <ssd:Connector name=\"{}\" kind=\"output\"><ssc:Real unit=\"{unit}\"/></ssd:Connector>\n", escape(n)));
        }
        s.push_str("        </ssd:Connectors>\n        <ssd:ParameterBindings>\n");
        for b in bindings {
            s.push_str(&format!(
                "          <ssd:ParameterBinding source=\"{b}\"/>\n"
            ));
        }
        if variant == Variant::Gradients {
            s.push_str("          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            s.push_str("              <ssv:ParameterSet version=\"1.0\" name=\"tangents\">\n                <ssv:Parameters>\n");
            s.push_str("                  <ssv:Parameter name=\"tangents\"><ssv:Boolean value=\"true\"/></ssv:Parameter>\n");
            s.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n");
        }
        s.push_str("        </ssd:ParameterBindings>\n      </ssd:Component>\n");
    };
    let aero_out = [
        ("gust_velocity".to_string(), "m/s"),
        ("lift".to_string(), "N"),
    ];
    component(
        &mut s,
        "aero",
        "gust_aero",
        "output",
        &["wing.ssv", "flight.ssv"],
        &aero_out,
    );
    // The structural unit: change this component's source to swap it (e.g. gust_beam.fmu).
    // Its connectors are the structural interface (STRUCTURAL_INTERFACE.md), which the
    // master checks against whatever unit the source names.
    let struct_bindings: &[&str] = if case.has_structure_ssv() {
        &["wing.ssv", "structure.ssv"]
    } else {
        &["wing.ssv"]
    };
    component(
        &mut s,
        "struct",
        unit,
        "input",
        struct_bindings,
        &struct_outputs(variant),
    );
    s.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
    for n in &names {
        let n = escape(n);
        s.push_str(&format!("      <ssd:Connection startElement=\"aero\" startConnector=\"{n}\" endElement=\"struct\" endConnector=\"{n}\"/>\n"));
    }
    s.push_str(&format!(r#"    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0.0" stopTime="1.0">
    <ssd:Annotations>
      <ssc:Annotation type="org.gust-uq.master">
        <Master stepSize="{step}">
          {max_qoi}
          <Qoi name="avg_strain_energy" reduction="{avg}" variable="struct.strain_energy"/>
          <Figure name="gust_response" title="Lift-Plus-Cruise wing in a 1-cos gust: gust at the root leading edge, tip displacement, strain energy"
              variables="aero.gust_velocity struct.tip_dz struct.strain_energy"/>
        </Master>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#, avg = case.setup.averaging.name(), step = case.step, max_qoi = if case.setup.ks_max_displacement {
        r#"<Qoi name="max_tip_displacement" reduction="ks" variable="struct.ks_displacement"/>"#
    } else {
        r#"<Qoi name="max_tip_displacement" reduction="max" variable="struct.tip_dz"/>"#
    }));
    s
}

fn ssv(name: &str, params: &[(&str, &str, String)]) -> String {
    let mut s = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<ssv:ParameterSet version=\"1.0\" name=\"{name}\"\n    xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\">\n  <ssv:Parameters>\n"
    );
    for (n, ty, v) in params {
        let unit = match *ty {
            "Real" => params_unit(n)
                .map(|u| format!(" unit=\"{u}\""))
                .unwrap_or_default(),
            _ => String::new(),
        };
        s.push_str(&format!(
            "    <ssv:Parameter name=\"{n}\"><ssv:{ty} value=\"{v}\"{unit}/></ssv:Parameter>\n"
        ));
    }
    s.push_str("  </ssv:Parameters>\n</ssv:ParameterSet>\n");
    s
}

fn params_unit(name: &str) -> Option<&'static str> {
    Some(match name {
        "wing.semi_span" | "wing.root_chord" | "gust_length" | "box.rib_thickness"
        | "wake_row_length" => "m",
        "V_inf" | "gust_peak" | "dynamic_pressure_speed" => "m/s",
        "gust_onset" | "time_step" => "s",
        "alpha_deg" => "deg",
        "gravity" => "m/s2",
        "ks_rho" => "1/m",
        "booms.inner_mass" | "booms.outer_mass" => "kg",
        _ => return None,
    })
}

/// `wing.ssv`: the geometry of `case` (docs/design.md section 4), bound to both units.
pub fn wing_ssv(case: &Case) -> String {
    let p = wing::Planform::default();
    ssv(
        "wing",
        &[
            ("wing.semi_span", "Real", format!("{:?}", p.semi_span)),
            ("wing.root_chord", "Real", format!("{:?}", p.root_chord)),
            ("wing.taper", "Real", format!("{:?}", p.taper)),
            ("wing.sweep_le_deg", "Real", format!("{:?}", p.sweep_le_deg)),
            ("wing.dihedral_deg", "Real", format!("{:?}", p.dihedral_deg)),
            (
                "wing.section",
                "String",
                wing::Section::parse(&case.setup.section)
                    .map(|s| s.name())
                    .unwrap_or_else(|_| case.setup.section.clone()),
            ),
        ],
    )
}

/// The script-model parameters of `setup` that belong to `component`.
fn own(setup: &Setup, component: &str) -> Vec<(&'static str, &'static str, String)> {
    setup
        .script_model_parameters()
        .into_iter()
        .filter(|(c, ..)| *c == component)
        .map(|(_, n, t, v)| (n, t, v))
        .collect()
}

/// `flight.ssv`: the nominal flight point and gust of `case` (docs/design.md section 4), and
/// for the paper case its aerodynamic conventions and discretisation.
pub fn flight_ssv(case: &Case) -> String {
    let n = crate::FlightPoint::NOMINAL;
    let s = &case.setup;
    let mut params = vec![
        ("V_inf", "Real", format!("{:?}", n.v_inf)),
        ("gust_length", "Real", format!("{:?}", n.gust_length)),
        ("gust_peak", "Real", format!("{:?}", n.gust_peak)),
        ("gust_onset", "Real", format!("{:?}", s.gust_onset)),
    ];
    if case.has_structure_ssv() {
        let convention = match s.gust_convention {
            GustConvention::Paper => "paper",
            GustConvention::Script => "script",
        };
        params.extend([
            ("alpha_deg", "Real", format!("{:?}", s.alpha_deg)),
            (
                "dynamic_pressure_speed",
                "Real",
                format!("{:?}", s.dynamic_pressure_speed.unwrap_or(0.0)),
            ),
            ("gust_convention", "String", convention.to_string()),
        ]);
        params.extend(case.numerics.aero_parameters());
        params.extend(own(s, "aero"));
    }
    ssv("flight", &params)
}

/// `structure.ssv`: the structural setup and substeps of the paper case, bound to the
/// structural unit.
pub fn structure_ssv(case: &Case) -> String {
    let s = &case.setup;
    let mut params = vec![
        ("start_at_rest", "Boolean", s.start_at_rest.to_string()),
        (
            "box.rib_thickness",
            "Real",
            format!("{:?}", s.rib_thickness),
        ),
    ];
    if s.gravity != 0.0 {
        params.push(("gravity", "Real", format!("{:?}", s.gravity)));
    }
    params.extend(case.numerics.struct_parameters());
    if case.step != PAPER_STEP {
        params.push(("time_step", "Real", format!("{:?}", case.step)));
    }
    params.extend(own(s, "struct"));
    ssv("structure", &params)
}

/// Every file of `case` with its text, by path relative to `examples/lpc_gust`.
pub fn case_files(case: &Case) -> Vec<(String, String)> {
    let path = |f: &str| {
        if case.folder.is_empty() {
            f.to_string()
        } else {
            format!("{}/{f}", case.folder)
        }
    };
    let [shell, beam] = STRUCTURAL_UNITS;
    let mut v = vec![(
        path(Variant::Loads.file_name()),
        ssd(case, Variant::Loads, shell),
    )];
    // The script case's model has no tangents (its section table refuses them) and no beam
    // counterpart (the full-contour shell, its skin pressure and gravity are the shell's).
    if !case.setup.script_model() {
        v.extend([
            (
                path(Variant::Gradients.file_name()),
                ssd(case, Variant::Gradients, shell),
            ),
            (path("system_beam.ssd"), ssd(case, Variant::Loads, beam)),
            (
                path("system_beam_gradients.ssd"),
                ssd(case, Variant::Gradients, beam),
            ),
        ]);
    }
    v.extend([
        (
            path(Variant::Fmi3.file_name()),
            ssd(case, Variant::Fmi3, shell),
        ),
        (path("wing.ssv"), wing_ssv(case)),
        (path("flight.ssv"), flight_ssv(case)),
    ]);
    if case.has_structure_ssv() {
        v.push((path("structure.ssv"), structure_ssv(case)));
    }
    v
}

/// Every generated file of the three cases.
pub fn files() -> Vec<(String, String)> {
    let mut v = case_files(&Case::baseline());
    v.extend(case_files(&Case::paper()));
    v.extend(case_files(&Case::script()));
    v
}

/// The `examples/lpc_gust` folder (this crate's manifest directory), against which the case
/// folders and [`FMU_DIR`] are resolved.
pub fn folder() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).to_path_buf()
}

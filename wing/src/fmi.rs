//! The FMI face of the shared geometry (docs/design.md section 3): the `wing.*` parameters and the
//! per-panel load-grid variables, declared once here so that the aerodynamic and the
//! structural unit (and any alternative structural unit built on this crate) use the same
//! names, units, defaults and value layout.

use crate::{Planform, Section, Wing};
use fmi_export::{Kind, RealRef, StringRef, TableBuilder, UnitError, UnitInfo, Values};

/// Handles of the `wing.*` geometry parameters.
#[derive(Debug, Clone)]
pub struct WingParams {
    /// `wing.semi_span`: half span b/2 \[m\].
    pub semi_span: RealRef,
    /// `wing.root_chord`: root chord c_r \[m\].
    pub root_chord: RealRef,
    /// `wing.taper`: taper ratio λ = c_t / c_r [-].
    pub taper: RealRef,
    /// `wing.sweep_le_deg`: leading-edge sweep Λ_LE \[deg\].
    pub sweep_le_deg: RealRef,
    /// `wing.dihedral_deg`: dihedral Γ \[deg\].
    pub dihedral_deg: RealRef,
    /// `wing.section`: the section name, parsed by [`Section::parse`].
    pub section: StringRef,
}

impl WingParams {
    /// Declares the six parameters with the baseline-wing defaults (docs/design.md section 4).
    pub fn declare(t: &mut TableBuilder) -> Self {
        let p = Planform::default();
        WingParams {
            semi_span: t.real("wing.semi_span", Kind::PARAMETER, Some(p.semi_span), "m", "Half span b/2, root at y = 0"),
            root_chord: t.real("wing.root_chord", Kind::PARAMETER, Some(p.root_chord), "m", "Root chord c_r"),
            taper: t.real("wing.taper", Kind::PARAMETER, Some(p.taper), "1", "Taper ratio c_t / c_r"),
            sweep_le_deg: t.real("wing.sweep_le_deg", Kind::PARAMETER, Some(p.sweep_le_deg), "deg", "Leading-edge sweep"),
            dihedral_deg: t.real("wing.dihedral_deg", Kind::PARAMETER, Some(p.dihedral_deg), "deg", "Dihedral"),
            section: t.string(
                "wing.section",
                Kind::PARAMETER,
                Some(&Section::default().name()),
                "Wing section: a NACA 4-digit code (`NACA 2417`) or `LS(1)-0417` (NASA TN D-7428 coordinates)",
            ),
        }
    }

    /// Reads and checks the wing; a bad value is refused with the parameter named.
    pub fn read(&self, v: &Values) -> Result<Wing, UnitError> {
        let planform = Planform {
            semi_span: v.get(self.semi_span),
            root_chord: v.get(self.root_chord),
            taper: v.get(self.taper),
            sweep_le_deg: v.get(self.sweep_le_deg),
            dihedral_deg: v.get(self.dihedral_deg),
        };
        let name = v.get_str(self.section);
        let airfoil = Section::parse(name).map_err(|e| UnitError::Parameter {
            name: "wing.section".into(),
            value: name.to_string(),
            reason: e.to_string(),
        })?;
        let wing = Wing { planform, airfoil };
        wing.validate().map_err(|e| match e {
            crate::GeometryError::Parameter { name, value, why } => UnitError::Parameter {
                name: name.into(),
                value: value.to_string(),
                reason: why.into(),
            },
            other => UnitError::Other(other.to_string()),
        })?;
        Ok(wing)
    }
}

/// Handles of one set of per-panel vectors `Fx[i,j]`, `Fy[i,j]`, `Fz[i,j]` (or a tangent
/// channel `tangent[k].Fx[i,j]`, or displacements `ux[i,j]` ...), index `i * ns + j`.
#[derive(Debug, Clone)]
pub struct PanelVars {
    /// The x (streamwise, aft) components, one per panel, index `i * ns + j`.
    pub x: Vec<RealRef>,
    /// The y (spanwise, towards the tip) components, one per panel, index `i * ns + j`.
    pub y: Vec<RealRef>,
    /// The z (up) components, one per panel, index `i * ns + j`.
    pub z: Vec<RealRef>,
}

impl PanelVars {
    /// Declares `{prefix}{names[c]}[i,j]` for the three components c over an `nc` x `ns` grid,
    /// each component also as the array `{prefix}{names[c]}` of dimensions `nc` x `ns` (the
    /// FMI 3.0 variable). Inputs get start 0.
    // Eight arguments, each a distinct attribute of the variable family. A parameter struct
    // would read better but changes the interface the structural unit (fmu-struct) calls;
    // kept until that crate moves with it.
    #[allow(clippy::too_many_arguments)]
    pub fn declare(
        t: &mut TableBuilder,
        prefix: &str,
        names: [&str; 3],
        kind: Kind,
        unit: &str,
        what: &str,
        nc: usize,
        ns: usize,
    ) -> Self {
        let start = matches!(
            kind.causality,
            fmi_export::model_description::Causality::Input
        )
        .then_some(0.0);
        let mut comp = |c: usize, axis: &str| {
            let mut refs = Vec::with_capacity(nc * ns);
            for i in 0..nc {
                for j in 0..ns {
                    let name = format!("{prefix}{}", crate::panel_var(names[c], i, j));
                    let desc = format!(
                        "{what}, {axis} component, panel (chordwise {}, spanwise {})",
                        i + 1,
                        j + 1
                    );
                    refs.push(t.real(&name, kind, start, unit, &desc));
                }
            }
            let desc = format!(
                "{what}, {axis} component, per panel: [i, j] with i = 1..{nc} chordwise, j = 1..{ns} spanwise"
            );
            t.array(&format!("{prefix}{}", names[c]), &desc, &[nc, ns], &refs);
            refs
        };
        PanelVars {
            x: comp(0, "x"),
            y: comp(1, "y"),
            z: comp(2, "z"),
        }
    }

    /// Reads the three components into `(x, y, z)` vectors.
    pub fn read(&self, v: &Values, out: &mut [Vec<f64>; 3]) {
        for (o, refs) in out.iter_mut().zip([&self.x, &self.y, &self.z]) {
            o.clear();
            o.extend(refs.iter().map(|&r| v.get(r)));
        }
    }

    /// Writes the three components.
    pub fn write(&self, v: &mut Values, x: &[f64], y: &[f64], z: &[f64]) {
        for (refs, src) in [(&self.x, x), (&self.y, y), (&self.z, z)] {
            for (&r, &s) in refs.iter().zip(src) {
                v.set(r, s);
            }
        }
    }
}

/// Names of the three sensitivity parameters the tangent channels k = 1..3 follow
/// (docs/design.md section 3).
pub const TANGENT_PARAMETERS: [&str; 3] = ["V_inf", "gust_length", "gust_peak"];

/// Prefix of tangent channel `k` (0-based): `tangent[k+1].`.
pub fn tangent_prefix(k: usize) -> String {
    format!("tangent[{}].", k + 1)
}

/// The load grid of the FMU interface, chordwise x spanwise panels (docs/design.md section 4:
/// nc = 6, ns = 24). It fixes the variable list of both units, so it is a constant of the
/// interface rather than a parameter.
pub const LOAD_GRID: (usize, usize) = (6, 24);

/// The model information of a gust-uq unit: version and author of the workspace, the
/// reference case's experiment (0 to 1 s at the communication step 0.01 s; docs/design.md
/// section 4) as the DefaultExperiment, and a fixed communication step (the aerodynamic
/// unit steps whole multiples of its internal step, the structural units their Newmark step).
pub fn unit_info(model_name: &str, model_identifier: &str, description: &str) -> UnitInfo {
    UnitInfo {
        model_name: model_name.into(),
        model_identifier: model_identifier.into(),
        description: description.into(),
        version: env!("CARGO_PKG_VERSION").into(),
        author: "gust-uq".into(),
        default_experiment: Some((0.0, 1.0, 0.01)),
        fixed_step: true,
        can_save_state: false,
    }
}

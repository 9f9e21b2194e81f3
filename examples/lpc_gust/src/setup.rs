//! The physical setup of a case: everything that distinguishes the paper's setup from this
//! project's baseline case, one field per difference (docs/paper-case.md).
//!
//! A [`Setup`] is applied the same way on both paths: as FMI parameter settings
//! (`component.variable=value`, [`Setup::settings`]) on any system file of this case, and as
//! solver configurations in-process ([`crate::inprocess`]). [`ladder`] walks from the
//! baseline to the paper case one difference at a time.

use crate::Numerics;
use fmu_aero::GustConvention;
use post::Reduction;

/// The setup of a run (flight point and mesh sizes aside).
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    /// Wing section (`wing.section` of both units).
    pub section: String,
    /// Angle of attack of the free stream \[deg\] (`aero.alpha_deg`).
    pub alpha_deg: f64,
    /// Gust onset T0 at the root leading edge \[s\] (`aero.gust_onset`).
    pub gust_onset: f64,
    /// Amplitude convention of the 1-cos gust (`aero.gust_convention`).
    pub gust_convention: GustConvention,
    /// Speed of the dynamic pressure that turns pressure coefficients into loads [m/s], or
    /// `None` for V_inf (`aero.dynamic_pressure_speed`, 0 meaning V_inf).
    pub dynamic_pressure_speed: Option<f64>,
    /// Structure at rest at t = 0 instead of in static equilibrium (`struct.start_at_rest`).
    pub start_at_rest: bool,
    /// Rib thickness \[m\] (`struct.box.rib_thickness`).
    pub rib_thickness: f64,
    /// Gravity [m/s²] on the box and the boom weights, 0 for none (`struct.gravity`).
    pub gravity: f64,
    /// How the strain energy is averaged over the communication points: the mean over the
    /// N + 1 points (the baseline's) or their sum divided by the N steps (the companion
    /// script's [`Reduction::StepAverage`]).
    pub averaging: Reduction,
    /// The maximum displacement as the companion script's KS aggregate (ρ = 300) of |u| over
    /// every degree of freedom and communication point (`struct.ks_rho` = 300 and the
    /// reduction [`Reduction::Ks`]; [`crate::Qois::ks_max_displacement`]) instead of the tip
    /// rib's maximum.
    pub ks_max_displacement: bool,
    /// With gravity on: the boom weights too (`struct.booms.*_mass` at their defaults), or
    /// the box's self-weight alone (both boom masses 0).
    pub booms: bool,
    /// Quasi-steady aerodynamics: the steady lattice at each step's onset flow, no wake
    /// memory (`aero.aerodynamics = quasi-steady`), instead of the unsteady lattice.
    pub quasi_steady: bool,
    /// The gust applied uniformly to every collocation point at once
    /// (`aero.gust_penetration = uniform`) instead of convected with the flow.
    pub uniform_gust: bool,
    /// A flat lattice whose strips' section loads come from the built-in lift table of the
    /// section (`aero.section_loads = table`) instead of the lattice on the camber line.
    pub section_table: bool,
    /// Skins over the whole section contour and ribs across the whole section
    /// (`struct.box.contour = full`) instead of the box between the spars.
    pub full_contour: bool,
    /// The companion script's load path: each panel's force as a pressure on the skin under
    /// it, along the normals, spilling into the spar and rib cells that touch the skin
    /// (`struct.load_path = skin_pressure`), instead of the RBE3 map.
    pub skin_pressure: bool,
}

/// Mach 0.18 at 1 m altitude in the standard atmosphere (a = 340.29 m/s): the companion
/// script's cruise speed, whose dynamic pressure it applies to the pressure coefficients.
pub const CRUISE_SPEED: f64 = 61.25;
/// The companion script's cruise pitch angle \[deg\].
pub const CRUISE_PITCH_DEG: f64 = 2.69268;
/// The section lift coefficient at which the script case's lift table stops rising: NASA TN
/// D-7428's abstract reports "maximum section lift coefficients greater than 2.0" for the
/// LS(1)-0417 (GA(W)-1) at Mach 0.10 to 0.28, Reynolds 2 to 20 million; its measured curves
/// are not at hand as numbers, so the stall is a plateau at that value.
pub const STALL_CL: f64 = 2.0;
/// The companion script's time step \[s\] (S70), the script case's communication step.
pub const SCRIPT_STEP: f64 = 0.005;
/// The paper's communication step \[s\].
pub const PAPER_STEP: f64 = 0.01;
/// Standard gravity [m/s²].
pub const STANDARD_GRAVITY: f64 = 9.80665;

impl Setup {
    /// This project's first reference case: NACA 2417 at 0°, static start, T0 = 0.05 s,
    /// 1 mm ribs, loads at V_inf, the paper's ½ Vp gust, mean strain energy.
    pub fn baseline() -> Self {
        Setup {
            section: "NACA 2417".into(),
            alpha_deg: 0.0,
            gust_onset: 0.05,
            gust_convention: GustConvention::Paper,
            dynamic_pressure_speed: None,
            start_at_rest: false,
            rib_thickness: 0.001,
            gravity: 0.0,
            averaging: Reduction::Mean,
            ks_max_displacement: false,
            booms: true,
            quasi_steady: false,
            uniform_gust: false,
            section_table: false,
            full_contour: false,
            skin_pressure: false,
        }
    }

    /// The paper case: the paper's text first, its companion script where the text is
    /// silent (docs/paper-case.md): at rest under the full load, T0 = 0.02 s, LS(1)-0417 at
    /// the cruise pitch 2.69268°, ribs 0.1 mm, loads at the cruise dynamic pressure, the
    /// text's ½ Vp gust, the script's step average of the strain energy, no gravity.
    pub fn paper() -> Self {
        Setup {
            section: "LS(1)-0417".into(),
            alpha_deg: CRUISE_PITCH_DEG,
            gust_onset: 0.02,
            gust_convention: GustConvention::Paper,
            dynamic_pressure_speed: Some(CRUISE_SPEED),
            start_at_rest: true,
            rib_thickness: 0.0001,
            gravity: 0.0,
            averaging: Reduction::StepAverage,
            ks_max_displacement: false,
            booms: true,
            quasi_steady: false,
            uniform_gust: false,
            section_table: false,
            full_contour: false,
            skin_pressure: false,
        }
    }

    /// The script case (docs/paper-case.md, "The script case"): our model of what the
    /// companion script does, read from its source: quasi-steady aerodynamics with a uniform
    /// gust of the script's amplitude V_p (1 − cos), a flat lattice at 0° whose strips take
    /// their lift from the LS(1)-0417 table, loads at the cruise dynamic pressure as a skin
    /// pressure on a shell over the whole section contour, self-weight and booms, at rest
    /// under the full load, the strain energy step-averaged and the maximum displacement as
    /// the KS aggregate of every degree of freedom; stepped at [`SCRIPT_STEP`].
    pub fn script() -> Self {
        Setup {
            alpha_deg: 0.0,
            gust_convention: GustConvention::Script,
            gravity: STANDARD_GRAVITY,
            ks_max_displacement: true,
            quasi_steady: true,
            uniform_gust: true,
            section_table: true,
            full_contour: true,
            skin_pressure: true,
            ..Setup::paper()
        }
    }

    /// The section lift curve of `section_table` (`aero.section_table`, α \[deg\] : c_l): the
    /// thin-airfoil line of the section's camber, c_l = 2π (α − α_L0), up to
    /// [`STALL_CL`], then held there (a stall plateau; docs/paper-case.md, "The script case").
    pub fn lift_table(&self) -> String {
        let a0 = wing::Section::parse(&self.section)
            .map(|s| s.zero_lift_angle_deg())
            .unwrap_or(0.0);
        let slope = 2.0 * std::f64::consts::PI * std::f64::consts::PI / 180.0;
        let cl = |a: f64| slope * (a - a0);
        let stall = a0 + STALL_CL / slope;
        format!(
            "-30:{:.6}, {stall:.6}:{STALL_CL:.1}, 90:{STALL_CL:.1}",
            cl(-30.0)
        )
    }

    /// Every parameter of the setup as `component.variable=value` settings, all of them
    /// (also those at their unit default), so that the settings fix the setup whatever the
    /// system file says.
    pub fn settings(&self) -> Vec<String> {
        let convention = match self.gust_convention {
            GustConvention::Paper => "paper",
            GustConvention::Script => "script",
        };
        vec![
            format!("aero.wing.section={}", self.section),
            format!("struct.wing.section={}", self.section),
            format!("aero.alpha_deg={:?}", self.alpha_deg),
            format!("aero.gust_onset={:?}", self.gust_onset),
            format!("aero.gust_convention={convention}"),
            format!(
                "aero.dynamic_pressure_speed={:?}",
                self.dynamic_pressure_speed.unwrap_or(0.0)
            ),
            format!("struct.start_at_rest={}", self.start_at_rest),
            format!("struct.box.rib_thickness={:?}", self.rib_thickness),
        ]
        .into_iter()
        .chain((self.gravity != 0.0).then(|| format!("struct.gravity={:?}", self.gravity)))
        .chain(
            self.script_model_parameters()
                .into_iter()
                .map(|(c, n, _, v)| format!("{c}.{n}={v}")),
        )
        .collect()
    }

    /// Whether any of the companion script's model options is on (their parameters below).
    pub fn script_model(&self) -> bool {
        !self.script_model_parameters().is_empty()
    }

    /// The parameters of the companion script's model options that are on, as (component,
    /// name, SSP type, value); off, the units run their defaults (the paper case's).
    pub fn script_model_parameters(
        &self,
    ) -> Vec<(&'static str, &'static str, &'static str, String)> {
        let text = |s: &str| s.to_string();
        let mut v = Vec::new();
        if self.ks_max_displacement {
            v.push(("struct", "ks_rho", "Real", format!("{:?}", post::KS_RHO)));
        }
        if self.gravity != 0.0 && !self.booms {
            v.push(("struct", "booms.inner_mass", "Real", text("0.0")));
            v.push(("struct", "booms.outer_mass", "Real", text("0.0")));
        }
        if self.section_table {
            v.push(("aero", "section_table", "String", self.lift_table()));
        }
        for (on, c, n, value) in [
            (self.quasi_steady, "aero", "aerodynamics", "quasi-steady"),
            (self.uniform_gust, "aero", "gust_penetration", "uniform"),
            (self.section_table, "aero", "section_loads", "table"),
            (self.full_contour, "struct", "box.contour", "full"),
            (self.skin_pressure, "struct", "load_path", "skin_pressure"),
        ] {
            if on {
                v.push((c, n, "String", text(value)));
            }
        }
        v
    }
}

/// One rung of the reproduction ladder: a label, what changed, and the setup after it.
#[derive(Debug, Clone, PartialEq)]
pub struct Rung {
    /// Short label (`start`, `T0`, ...).
    pub label: &'static str,
    /// The change, in words.
    pub change: &'static str,
    /// The setup with this and every earlier change.
    pub setup: Setup,
    /// The communication step \[s\] with this and every earlier change.
    pub step: f64,
    /// The discretisation of the rung; `None`: the baseline's, [`Numerics::baseline`].
    pub numerics: Option<Numerics>,
}

/// From the baseline to the paper case one change at a time, then the two options the
/// paper case leaves off (the script's gust amplitude, gravity).
pub fn ladder() -> Vec<Rung> {
    let mut s = Setup::baseline();
    let mut rungs = vec![Rung {
        label: "baseline",
        change: "this project's first case",
        setup: s.clone(),
        step: PAPER_STEP,
        numerics: None,
    }];
    let mut step = |label, change, f: &dyn Fn(&mut Setup)| {
        f(&mut s);
        rungs.push(Rung {
            label,
            change,
            setup: s.clone(),
            step: PAPER_STEP,
            numerics: None,
        });
    };
    step(
        "start",
        "structure at rest under the full load at t = 0",
        &|s| s.start_at_rest = true,
    );
    step("T0", "gust onset 0.02 s", &|s| s.gust_onset = 0.02);
    step("section", "LS(1)-0417 instead of NACA 2417", &|s| {
        s.section = "LS(1)-0417".into()
    });
    step("angle", "cruise pitch 2.69268 deg", &|s| {
        s.alpha_deg = CRUISE_PITCH_DEG
    });
    step("thicknesses", "ribs 0.1 mm", &|s| s.rib_thickness = 0.0001);
    step(
        "averaging",
        "strain energy summed over all levels / steps",
        &|s| s.averaging = Reduction::StepAverage,
    );
    step(
        "dynamic pressure",
        "loads at the cruise dynamic pressure (61.25 m/s)",
        &|s| s.dynamic_pressure_speed = Some(CRUISE_SPEED),
    );
    step(
        "gust convention",
        "option: the script's Vp (1 - cos) gust",
        &|s| s.gust_convention = GustConvention::Script,
    );
    step("gravity", "option: self-weight and boom weights", &|s| {
        s.gravity = STANDARD_GRAVITY
    });
    rungs
}

/// From the paper case to the script case one change at a time (docs/paper-case.md, "The
/// script case"): the script's gust amplitude, its angle, gravity, then the aerodynamic
/// model, the step, the structure, the load path and the maximum displacement's definition.
pub fn script_ladder() -> Vec<Rung> {
    let mut s = Setup::paper();
    let mut dt = PAPER_STEP;
    let mut n = Numerics::paper();
    let mut rungs = vec![Rung {
        label: "paper case",
        change: "our model of the paper's text",
        setup: s.clone(),
        step: dt,
        numerics: Some(n),
    }];
    let mut step = |label, change, f: &dyn Fn(&mut Setup, &mut f64, &mut Numerics)| {
        f(&mut s, &mut dt, &mut n);
        rungs.push(Rung {
            label,
            change,
            setup: s.clone(),
            step: dt,
            numerics: Some(n),
        });
    };
    step(
        "gust convention",
        "the script's Vp (1 - cos) gust",
        &|s, _, _| s.gust_convention = GustConvention::Script,
    );
    step(
        "angle",
        "0 deg: the script's velocities overwrite the cruise pitch",
        &|s, _, _| s.alpha_deg = 0.0,
    );
    step("gravity", "self-weight and boom weights", &|s, _, _| {
        s.gravity = STANDARD_GRAVITY
    });
    step(
        "lattice",
        "6 x 24 lattice marched at 0.005 s (the quasi-steady solver marches)",
        &|_, _, n| *n = Numerics::script(),
    );
    step(
        "quasi-steady",
        "steady lattice at each step's onset flow (gust convected)",
        &|s, _, _| s.quasi_steady = true,
    );
    step(
        "uniform gust",
        "the gust on every lattice point at once",
        &|s, _, _| s.uniform_gust = true,
    );
    step(
        "section table",
        "flat lattice, strip lift from the LS(1)-0417 table",
        &|s, _, _| s.section_table = true,
    );
    step("step", "communication step 0.005 s", &|_, dt, _| {
        *dt = SCRIPT_STEP
    });
    step(
        "full contour",
        "skins over the whole section, ribs across it",
        &|s, _, _| s.full_contour = true,
    );
    step(
        "skin pressure",
        "loads as skin pressure, spilling into spars and ribs",
        &|s, _, _| s.skin_pressure = true,
    );
    step(
        "KS (the script case)",
        "maximum displacement: KS (rho 300) over every dof and time",
        &|s, _, _| s.ks_max_displacement = true,
    );
    rungs
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ladder_runs_from_the_baseline_through_the_paper_case() {
        let l = ladder();
        assert_eq!(l[0].setup, Setup::baseline());
        let paper = l.iter().find(|r| r.label == "dynamic pressure").unwrap();
        assert_eq!(paper.setup, Setup::paper());
        // Each rung changes exactly one setting.
        for w in l.windows(2) {
            let (a, b) = (w[0].setup.settings(), w[1].setup.settings());
            let changed =
                a.iter().zip(&b).filter(|(x, y)| x != y).count() + b.len().abs_diff(a.len());
            let averaging = w[0].setup.averaging != w[1].setup.averaging;
            let section = w[1].label == "section";
            assert_eq!(
                changed + averaging as usize,
                if section { 2 } else { 1 },
                "{}",
                w[1].label
            );
        }
    }

    #[test]
    fn the_script_ladder_runs_from_the_paper_case_to_the_script_case() {
        let l = script_ladder();
        assert_eq!(l[0].setup, Setup::paper());
        let last = l.last().unwrap();
        assert_eq!(
            (&last.setup, last.step, last.numerics),
            (&Setup::script(), SCRIPT_STEP, Some(Numerics::script()))
        );
        // Each rung changes exactly one setting or the step (gravity adds one setting).
        for w in l.windows(2) {
            let map = |s: &Setup| -> std::collections::BTreeMap<String, String> {
                s.settings()
                    .iter()
                    .map(|t| {
                        let (k, v) = t.split_once('=').unwrap();
                        (k.to_string(), v.to_string())
                    })
                    .collect()
            };
            let (a, b) = (map(&w[0].setup), map(&w[1].setup));
            let keys: std::collections::BTreeSet<_> = a.keys().chain(b.keys()).collect();
            // The lift table comes with the table mode: one change.
            let changed = keys
                .iter()
                .filter(|k| k.as_str() != "aero.section_table" && a.get(**k) != b.get(**k))
                .count()
                + (w[0].step != w[1].step) as usize
                + (w[0].numerics != w[1].numerics) as usize;
            assert_eq!(changed, 1, "{}", w[1].label);
        }
    }
}

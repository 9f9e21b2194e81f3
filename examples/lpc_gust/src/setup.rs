//! The physical setup of a case: everything that distinguishes the paper's setup from this
//! project's baseline case, one field per difference (docs/paper-case.md).
//!
//! A [`Setup`] is applied the same way on both paths: as FMI parameter settings
//! (`component.variable=value`, [`Setup::settings`]) on any system file of this case, and as
//! solver configurations in-process ([`crate::inprocess`]). [`ladder`] walks from the
//! baseline to the paper case one difference at a time.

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
}

/// Mach 0.18 at 1 m altitude in the standard atmosphere (a = 340.29 m/s): the companion
/// script's cruise speed, whose dynamic pressure it applies to the pressure coefficients.
pub const CRUISE_SPEED: f64 = 61.25;
/// The companion script's cruise pitch angle \[deg\].
pub const CRUISE_PITCH_DEG: f64 = 2.69268;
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
        }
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
            self.ks_max_displacement
                .then(|| format!("struct.ks_rho={:?}", post::KS_RHO)),
        )
        .collect()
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
}

/// From the baseline to the paper case one change at a time, then the two options the
/// paper case leaves off (the script's gust amplitude, gravity).
pub fn ladder() -> Vec<Rung> {
    let mut s = Setup::baseline();
    let mut rungs = vec![Rung {
        label: "baseline",
        change: "this project's first case",
        setup: s.clone(),
    }];
    let mut step = |label, change, f: &dyn Fn(&mut Setup)| {
        f(&mut s);
        rungs.push(Rung {
            label,
            change,
            setup: s.clone(),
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
}

//! The lattice honours the section's camber: the steady zero-lift angle of a cambered,
//! untwisted rectangular wing of very high aspect ratio is its section's, which for the
//! inviscid lattice is the thin-airfoil integral of the camber line
//! ([`wing::Section::zero_lift_angle_deg`]). (At aspect ratio 12 the lifting-surface value
//! is 2.5 % beyond the two-dimensional one: lifting-line theory's "an untwisted wing has the
//! section's α_L0" holds only as AR → ∞.)

use crate::common;
use common::*;
use fmu_aero::Scheme;

/// Within 2 % on a 48-panel chord; the reference lattice's 6 chordwise panels miss part of
/// the LS(1)-0417's steep aft camber (its trailing-edge panel spans 0.83 to 1.0 c) and give
/// about −3.9°, printed for the record.
#[test]
fn the_lattice_zero_lift_angle_is_the_sections() {
    for section in ["NACA 2417", "NACA 4417", "LS(1)-0417"] {
        let thin = wing::Section::parse(section).unwrap().zero_lift_angle_deg();
        let coarse = lattice_zero_lift_angle(section, 6, Scheme::KATZ_PLOTKIN);
        let fine = lattice_zero_lift_angle(section, 48, Scheme::KATZ_PLOTKIN);
        println!("{section}: α_L0 thin airfoil {thin:.3}°, lattice nc 6: {coarse:.3}° ({:+.2} %), nc 48: {fine:.3}° ({:+.2} %)",
            100.0 * (coarse / thin - 1.0), 100.0 * (fine / thin - 1.0));
        assert!(
            (fine / thin - 1.0).abs() < 0.02,
            "{section}: {fine} vs {thin}"
        );
    }
}

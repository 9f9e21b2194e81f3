//! Timings of writing, reading, validating and deriving the model structure for
//! descriptions of 300, 3 000 and 30 000 variables shaped like the project's units
//! (parameters, per-panel load outputs with structured names, units declared), and the
//! cost per variable, which stays flat if every step is linear.
//!
//! `cargo run --release -p model-description --example bench [outputs ...]` (default sizes
//! 300 3000 30000; the last two are compared).

use std::time::Instant;

use model_description::*;

fn description(outputs: usize) -> ModelDescription {
    let real = |unit: &str, start: Option<f64>| {
        VariableKind::Real(RealAttributes {
            unit: Some(unit.into()),
            start,
            ..Default::default()
        })
    };
    let mut vars = vec![ScalarVariable::new("time", 0, real("s", None))
        .with(Causality::Independent, Variability::Continuous)];
    for (i, name) in [
        "wing.semi_span",
        "wing.root_chord",
        "wing.taper",
        "V_inf",
        "gust_length",
        "gust_peak",
    ]
    .iter()
    .enumerate()
    {
        vars.push(
            ScalarVariable::new(*name, 1 + i as u32, real("m", Some(1.0 + i as f64)))
                .with(Causality::Parameter, Variability::Fixed),
        );
    }
    let ns = 24;
    for k in 0..outputs {
        let (c, rest) = (["Fx", "Fy", "Fz"][k % 3], k / 3);
        let name = format!("{c}[{},{}]", rest / ns + 1, rest % ns + 1);
        let vr = vars.len() as u32;
        vars.push(
            ScalarVariable::new(name, vr, real("N", None))
                .with(Causality::Output, Variability::Continuous)
                .with_initial(Some(Initial::Calculated))
                .with_description("load on panel <i,j> & \"tangent\""),
        );
    }
    let unit = |name: &str| UnitDefinition {
        name: name.into(),
        base_unit: Some(BaseUnit::default()),
        display_units: vec![],
    };
    let mut md = ModelDescription {
        model_name: "bench".into(),
        guid: "{bench}".into(),
        variable_naming_convention: Some(NamingConvention::Structured),
        co_simulation: Some(CoSimulation {
            model_identifier: "bench".into(),
            ..Default::default()
        }),
        unit_definitions: vec![unit("s"), unit("m"), unit("N")],
        model_variables: vars,
        ..Default::default()
    };
    md.model_structure = ModelStructure::derive(&md.model_variables);
    md
}

/// Median wall time of `f` over `reps` runs, in milliseconds.
fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let start = Instant::now();
            std::hint::black_box(f());
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[reps / 2]
}

fn main() {
    println!(
        "{:>8} {:>9} | {:>10} {:>10} {:>10} {:>10} | per variable [µs]: write read validate derive",
        "vars", "XML [kB]", "write [ms]", "read [ms]", "valid [ms]", "derive [ms]"
    );
    let sizes: Vec<usize> = std::env::args()
        .skip(1)
        .filter_map(|a| a.parse().ok())
        .collect();
    let sizes = if sizes.len() >= 2 {
        sizes
    } else {
        vec![300, 3_000, 30_000]
    };
    let mut per_var = Vec::new();
    for &outputs in &sizes {
        let md = description(outputs);
        let n = md.model_variables.len() as f64;
        let xml = md.to_xml();
        assert_eq!(
            ModelDescription::from_xml(&xml).as_ref(),
            Ok(&md),
            "round trip"
        );
        assert_eq!(md.validate(), Ok(()));
        let reps = if outputs > 10_000 { 5 } else { 21 };
        let w = time(reps, || md.to_xml());
        let r = time(reps, || ModelDescription::from_xml(&xml));
        let v = time(reps, || md.validate());
        let d = time(reps, || ModelStructure::derive(&md.model_variables));
        let us = |ms: f64| ms * 1e3 / n;
        println!(
            "{:>8} {:>9.0} | {w:>10.3} {r:>10.3} {v:>10.3} {d:>10.3} | {:.3} {:.3} {:.3} {:.3}",
            n,
            xml.len() as f64 / 1e3,
            us(w),
            us(r),
            us(v),
            us(d)
        );
        per_var.push([us(w), us(r), us(v), us(d)]);
    }
    let (a, b) = (per_var.len() - 2, per_var.len() - 1);
    let ratio: Vec<String> = (0..4)
        .map(|k| format!("{:.2}", per_var[b][k] / per_var[a][k]))
        .collect();
    println!(
        "cost per variable, {} vs {} outputs (1.00 = linear): write {}, read {}, validate {}, derive {}",
        sizes[b], sizes[a], ratio[0], ratio[1], ratio[2], ratio[3]
    );
}

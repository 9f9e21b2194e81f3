//! The wing-box mesh: size, conformity (no hanging nodes), consistent normals, node sets,
//! parameter validation, VTK output.

use fmu_struct::wingbox::{
    WingBox, WingBoxConfig, WingBoxError, FIRST_RIB, LOWER_SKIN, UPPER_SKIN,
};
use std::collections::HashMap;
use wing::Wing;

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[test]
fn default_mesh_size_and_node_sets() {
    let wing = Wing::default();
    let wb = WingBox::new(&wing, &WingBoxConfig::default()).unwrap();
    let nq = wb.mesh.quads.len();
    println!(
        "default mesh: {nq} quads, {} nodes, {} dofs",
        wb.mesh.nodes.len(),
        wb.mesh.dof_count()
    );
    assert!((2000..=2500).contains(&nq), "{nq} cells");
    assert_eq!(wb.mesh.sections.len(), 4 + 9);
    assert_eq!(wb.mesh.section_names[FIRST_RIB + 8], "rib_9");
    // Root nodes are exactly the nodes at y = 0, tip-rib nodes exactly those at y = b/2.
    let half = wing.planform.semi_span;
    let at = |y: f64| -> Vec<usize> {
        (0..wb.mesh.nodes.len())
            .filter(|&n| wb.mesh.nodes[n][1] == y)
            .collect()
    };
    assert_eq!(wb.root_nodes, at(0.0));
    assert_eq!(wb.tip_rib_nodes, at(half));
    assert_eq!(wb.fixed_dofs().len(), 6 * wb.root_nodes.len());
    // Refining by 2 multiplies the cell count by 4.
    let fine = WingBox::new(
        &wing,
        &WingBoxConfig {
            refine: 2,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(fine.mesh.quads.len(), 4 * nq);
    // Mass from the geometry: a plausible aluminium box (skins dominate: 2 x 10 mm over the box
    // planform of about 0.5 c x b/2).
    let box_area = 0.5 * wing.planform.half_area();
    let skins = 2.0 * 2700.0 * 0.010 * box_area;
    let m = wb.mesh_mass();
    println!("mesh mass {m:.2} kg, skin estimate {skins:.2} kg");
    assert!(m > skins && m < 1.15 * skins, "{m}");
}

#[test]
fn mesh_is_conforming() {
    let wb = WingBox::new(&Wing::default(), &WingBoxConfig::default()).unwrap();
    let mesh = &wb.mesh;
    // Every edge: shared by exactly two cells of one part, or a junction of several parts.
    let mut edges: HashMap<(usize, usize), Vec<usize>> = HashMap::new();
    for (c, q) in mesh.quads.iter().enumerate() {
        for e in 0..4 {
            let (a, b) = (q[e], q[(e + 1) % 4]);
            edges.entry((a.min(b), a.max(b))).or_default().push(c);
        }
    }
    let (mut interior, mut junction) = (0, 0);
    for (e, cells) in &edges {
        let mut parts: Vec<usize> = cells.iter().map(|&c| mesh.cell_section[c]).collect();
        parts.sort_unstable();
        parts.dedup();
        if parts.len() == 1 {
            assert_eq!(
                cells.len(),
                2,
                "edge {e:?} of part {} has {} cells",
                parts[0],
                cells.len()
            );
            interior += 1;
        } else {
            assert!(cells.len() >= 2, "edge {e:?}");
            junction += 1;
        }
    }
    println!("{interior} interior edges, {junction} junction edges");
    // No hanging nodes: no node lies in the interior of another cell's edge.
    let mut hanging = 0;
    for &(a, b) in edges.keys() {
        let (pa, pb) = (mesh.nodes[a], mesh.nodes[b]);
        let d = sub(pb, pa);
        let l2 = dot(d, d);
        for (n, &p) in mesh.nodes.iter().enumerate() {
            if n == a || n == b {
                continue;
            }
            let t = dot(sub(p, pa), d) / l2;
            if t > 1e-9 && t < 1.0 - 1e-9 {
                let r = sub(p, [pa[0] + t * d[0], pa[1] + t * d[1], pa[2] + t * d[2]]);
                if dot(r, r) < 1e-18 * l2 {
                    hanging += 1;
                }
            }
        }
    }
    assert_eq!(hanging, 0);
    // No duplicate nodes either (coincident nodes would disconnect the parts).
    let mut keys: Vec<[i64; 3]> = mesh
        .nodes
        .iter()
        .map(|p| p.map(|x| (x * 1e9).round() as i64))
        .collect();
    keys.sort_unstable();
    keys.dedup();
    assert_eq!(keys.len(), mesh.nodes.len());
}

#[test]
fn normals_are_consistent_per_part() {
    let wb = WingBox::new(&Wing::default(), &WingBoxConfig::default()).unwrap();
    let mesh = &wb.mesh;
    let expected = |s: usize| match s {
        UPPER_SKIN => [0.0, 0.0, 1.0],
        LOWER_SKIN => [0.0, 0.0, -1.0],
        2 => [-1.0, 0.0, 0.0],
        3 => [1.0, 0.0, 0.0],
        _ => [0.0, 1.0, 0.0],
    };
    for (c, q) in mesh.quads.iter().enumerate() {
        let x = q.map(|n| mesh.nodes[n]);
        let nrm = cross(sub(x[2], x[0]), sub(x[3], x[1]));
        let cosang = dot(nrm, expected(mesh.cell_section[c])) / dot(nrm, nrm).sqrt();
        assert!(
            cosang > 0.9,
            "cell {c} section {} normal {nrm:?}",
            mesh.cell_section[c]
        );
    }
    // Within a part, neighbouring cells traverse their shared edge in opposite directions.
    let mut directed: HashMap<(usize, usize, usize), usize> = HashMap::new();
    for (c, q) in mesh.quads.iter().enumerate() {
        for e in 0..4 {
            let k = (mesh.cell_section[c], q[e], q[(e + 1) % 4]);
            assert!(
                directed.insert(k, c).is_none(),
                "edge {k:?} traversed twice in the same direction"
            );
        }
    }
}

#[test]
fn bad_parameters_are_named() {
    let wing = Wing::default();
    let cases: Vec<(WingBoxConfig, &str)> = vec![
        (
            WingBoxConfig {
                skin_thickness: 0.0,
                ..Default::default()
            },
            "box.skin_thickness",
        ),
        (
            WingBoxConfig {
                spar_thickness: f64::NAN,
                ..Default::default()
            },
            "box.spar_thickness",
        ),
        (
            WingBoxConfig {
                rear_spar: 0.1,
                ..Default::default()
            },
            "box.rear_spar",
        ),
        (
            WingBoxConfig {
                ribs: 1,
                ..Default::default()
            },
            "box.ribs",
        ),
        (
            WingBoxConfig {
                chord_cells: 0,
                ..Default::default()
            },
            "mesh.chord_cells",
        ),
        (
            WingBoxConfig {
                refine: 100_000,
                ..Default::default()
            },
            "mesh.refine",
        ),
    ];
    for (cfg, name) in cases {
        let e = WingBox::new(&wing, &cfg).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
    let mut cfg = WingBoxConfig::default();
    cfg.material.e = -1.0;
    assert!(matches!(
        cfg.validate(),
        Err(WingBoxError::Parameter {
            name: "material.E",
            ..
        })
    ));
    cfg.material.e = 69e9;
    cfg.material.nu = 0.5;
    assert!(cfg
        .validate()
        .unwrap_err()
        .to_string()
        .contains("material.nu"));
    let mut w = Wing::default();
    w.planform.root_chord = -2.0;
    assert!(WingBox::new(&w, &WingBoxConfig::default())
        .unwrap_err()
        .to_string()
        .contains("wing.root_chord"));
}

#[test]
fn vtk_series_is_written() {
    use fmu_struct::vtk::{vtu_string, VtkSeries};
    let wb = WingBox::new(
        &Wing::default(),
        &WingBoxConfig {
            chord_cells: 2,
            height_cells: 1,
            bay_cells: 1,
            ..Default::default()
        },
    )
    .unwrap();
    let u: Vec<f64> = (0..wb.mesh.dof_count()).map(|k| k as f64 * 1e-3).collect();
    let s = vtu_string(&wb.mesh, Some(&u)).unwrap();
    assert!(s.contains(&format!(
        "NumberOfPoints=\"{}\" NumberOfCells=\"{}\"",
        wb.mesh.nodes.len(),
        wb.mesh.quads.len()
    )));
    assert!(s.contains("Name=\"displacement\"") && s.contains("Name=\"section_id\""));
    assert!(vtu_string(&wb.mesh, Some(&u[1..])).is_err());
    let dir = std::env::temp_dir().join(format!("wingbox_vtk_{}", std::process::id()));
    let mut series = VtkSeries::new(&dir).unwrap();
    series.write(0.0, &wb.mesh, &u).unwrap();
    series.write(0.01, &wb.mesh, &u).unwrap();
    let pvd = std::fs::read_to_string(dir.join("series.pvd")).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 2);
    assert!(dir.join("step_000001.vtu").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

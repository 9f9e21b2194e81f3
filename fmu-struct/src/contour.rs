//! The full-contour wing box (`box.contour = full`, docs/design.md section 6): skins that
//! follow the section's upper and lower surfaces from the leading to the trailing edge, the
//! two spar webs where the box has them, and ribs that fill the whole section.
//!
//! Section layout (section coordinates ξ = x/c, ζ = z/c, mapped to the wing frame by
//! [`wing::Wing::surface_point`] at every span station):
//! - between the spars the nodes are those of the box mesher ([`crate::wingbox`]): chord
//!   stations ξ_i = x_f + (x_r − x_f) i/nx, heights ζ = z_l + (z_u − z_l) k/nz;
//! - nose (0 ≤ ξ ≤ x_f): n_u upper and n_l lower cells at ξ = x_f (1 − cos(π i / 2n)), which
//!   clusters the stations at the leading edge where z ∝ √ξ (so the cells have nearly equal
//!   arc length); both surfaces meet at the leading-edge node (ξ = 0, ζ = z_c(0));
//! - tail (x_r ≤ ξ ≤ 1): uniform stations; upper and lower skin meet at one trailing-edge node
//!   at (1, ½ (z_u(1) + z_l(1))). A closed section (NACA 4-digit with the closed-edge
//!   coefficient) closes there exactly; a blunt one (the LS(1)-0417, 0.71 % of the chord
//!   thick at ξ = 1) is pinched closed over its last skin cells instead of carrying a
//!   trailing-edge web: the shell has no wall across the blunt edge, and the last cells of each
//!   skin tilt by about half the edge thickness over their length.
//!
//! The cell counts follow the box's chordwise cell size h = (x_r − x_f)/nx: each nose and tail
//! surface gets ⌈arc length / h⌉ cells (at least 2), then adjusted upward to the nearest counts
//! the rib mesh below accepts.
//!
//! Ribs. Between the spars the rib is the box's structured (i, k) grid. The nose and the tail
//! are not four-sided: the tail has three corners (the rear spar's ends and the trailing edge),
//! the nose two (the front spar's ends; the leading edge is smooth). A three-cornered region
//! with side counts (n₁, n₂, n₃) (n₁ + n₂ + n₃ even, each below the sum of the other two by
//! at least 2) is split into three quadrilateral patches meeting at an interior point, the
//! side counts dividing as s = (n₁ + n₂ − n₃)/2, n₁ − s and k = (n₂ + n₃ − n₁)/2 (the
//! classic "triangle to three quads" split), each patch meshed by transfinite (Coons)
//! interpolation of its four sides (Gordon & Hall, *Construction of curvilinear co-ordinate
//! systems and applications to mesh generation*, IJNME 7 (1973) 461-477). The nose is cut into
//! two such regions by a straight line from the front spar's middle node to the leading edge.
//! Every rib node on the contour or the spars is the skin's or spar's node, so the mesh is
//! conforming; this needs at least 4 cells through the box height (`mesh.height_cells` x
//! `mesh.refine` ≥ 4).

// Index loops mirror the (i, k) grid notation of the module docs.
#![allow(clippy::needless_range_loop)]

use crate::mesh::{Mesh, Section};
use crate::wingbox::{
    Contour, Station, WingBox, WingBoxConfig, WingBoxError, FIRST_RIB, FRONT_SPAR, LOWER_SKIN,
    MAX_CELLS, REAR_SPAR, UPPER_SKIN,
};
use wing::Wing;

impl WingBox {
    /// Meshes the shell of `wing` that `contour` names, with the layout and density of `cfg`:
    /// [`WingBox::new`] or [`full_contour`] (here, so that the box's module does not import
    /// this one).
    pub fn build(wing: &Wing, cfg: &WingBoxConfig, contour: Contour) -> Result<Self, WingBoxError> {
        match contour {
            Contour::Box => Self::new(wing, cfg),
            Contour::Full => full_contour(wing, cfg),
        }
    }
}

/// A point in section coordinates (ξ, ζ) \[chords\].
type P2 = (f64, f64);

/// Arc length \[chords\] of ζ = `f`(ξ) between `a` and `b`, as the length of a 400-segment
/// polyline.
fn arc(f: impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let n = 400;
    let mut len = 0.0;
    let mut prev = (a, f(a));
    for s in 1..=n {
        let x = a + (b - a) * s as f64 / n as f64;
        let p = (x, f(x));
        len += ((p.0 - prev.0).powi(2) + (p.1 - prev.1).powi(2)).sqrt();
        prev = p;
    }
    len
}

/// Whether a three-cornered region with side counts (a, b, c) has the three-patch split:
/// an even sum and each count at least 2 below the sum of the other two.
fn split_ok(a: usize, b: usize, c: usize) -> bool {
    let (a, b, c) = (a as i64, b as i64, c as i64);
    (a + b + c) % 2 == 0 && a + b - c >= 2 && a + c - b >= 2 && b + c - a >= 2
}

/// The section layout: points, the polylines of the parts and the rib cells.
struct Layout {
    /// Points (ξ, ζ); the first `every` exist at every span station, the rest on ribs only.
    pts: Vec<P2>,
    every: usize,
    /// Upper and lower contour, leading edge to trailing edge (point indices).
    upper: Vec<usize>,
    lower: Vec<usize>,
    /// Spar webs, lower skin to upper skin (k = 0..=nz).
    front: Vec<usize>,
    rear: Vec<usize>,
    /// Rib cells (point indices), any orientation (fixed when the mesh is built).
    rib: Vec<[usize; 4]>,
}

impl Layout {
    fn push(&mut self, p: P2) -> usize {
        self.pts.push(p);
        self.pts.len() - 1
    }

    /// Interior points of the straight line from point `a` to `b` in `n` equal cells, with
    /// both ends: the node list a, ..., b.
    fn line(&mut self, a: usize, b: usize, n: usize) -> Vec<usize> {
        let (pa, pb) = (self.pts[a], self.pts[b]);
        let mut v = vec![a];
        for s in 1..n {
            let t = s as f64 / n as f64;
            v.push(self.push((pa.0 + t * (pb.0 - pa.0), pa.1 + t * (pb.1 - pa.1))));
        }
        v.push(b);
        v
    }

    /// Structured cells by transfinite interpolation of four sides: `bottom` and `top` run in
    /// u (same length), `left` and `right` in v (same length); bottom[0] = left[0],
    /// bottom[last] = right[0], top[0] = left[last], top[last] = right[last].
    fn coons(&mut self, bottom: &[usize], top: &[usize], left: &[usize], right: &[usize]) {
        let (nu, nv) = (bottom.len() - 1, left.len() - 1);
        debug_assert!(top.len() == nu + 1 && right.len() == nv + 1);
        let mut g = vec![vec![usize::MAX; nv + 1]; nu + 1];
        for i in 0..=nu {
            g[i][0] = bottom[i];
            g[i][nv] = top[i];
        }
        g[0].copy_from_slice(left);
        g[nu].copy_from_slice(right);
        let p = |k: usize, pts: &[P2]| pts[k];
        let (c00, c10, c01, c11) = (
            p(bottom[0], &self.pts),
            p(bottom[nu], &self.pts),
            p(top[0], &self.pts),
            p(top[nu], &self.pts),
        );
        for i in 1..nu {
            for j in 1..nv {
                let (u, v) = (i as f64 / nu as f64, j as f64 / nv as f64);
                let (b, t) = (p(bottom[i], &self.pts), p(top[i], &self.pts));
                let (l, r) = (p(left[j], &self.pts), p(right[j], &self.pts));
                let f = |b: f64, t: f64, l: f64, r: f64, c: [f64; 4]| {
                    (1.0 - v) * b + v * t + (1.0 - u) * l + u * r
                        - ((1.0 - u) * (1.0 - v) * c[0]
                            + u * (1.0 - v) * c[1]
                            + (1.0 - u) * v * c[2]
                            + u * v * c[3])
                };
                let x = f(b.0, t.0, l.0, r.0, [c00.0, c10.0, c01.0, c11.0]);
                let z = f(b.1, t.1, l.1, r.1, [c00.1, c10.1, c01.1, c11.1]);
                g[i][j] = self.push((x, z));
            }
        }
        for i in 0..nu {
            for j in 0..nv {
                self.rib
                    .push([g[i][j], g[i + 1][j], g[i + 1][j + 1], g[i][j + 1]]);
            }
        }
    }

    /// Three-patch split of the region bounded by `s1` (corner P0 to P1), `s2` (P1 to P2) and
    /// `s3` (P2 to P0), node lists sharing their end nodes (module docs).
    fn triangle(&mut self, s1: &[usize], s2: &[usize], s3: &[usize]) {
        let (n1, n2, n3) = (s1.len() - 1, s2.len() - 1, s3.len() - 1);
        debug_assert!(split_ok(n1, n2, n3));
        let k = (n2 + n3 - n1) / 2;
        let s = n2 - k; // cells of P0's patch along s1
        let (m1, m2, m3) = (s1[s], s2[k], s3[n3 - k]);
        let (a, b, c) = (self.pts[m1], self.pts[m2], self.pts[m3]);
        let o = self.push(((a.0 + b.0 + c.0) / 3.0, (a.1 + b.1 + c.1) / 3.0));
        let l1 = self.line(m1, o, k); // shared by P0's and P1's patch
        let l2 = self.line(m2, o, n1 - s); // P1's and P2's
        let l3 = self.line(m3, o, s); // P2's and P0's
        let rev = |v: &[usize]| -> Vec<usize> { v.iter().rev().copied().collect() };
        // P0: bottom P0→M1, top M3→O, left P0→M3, right M1→O.
        self.coons(&s1[..=s], &l3, &rev(&s3[n3 - k..]), &l1);
        // P1: bottom P1→M2, top M1→O, left P1→M1, right M2→O.
        self.coons(&s2[..=k], &l1, &rev(&s1[s..]), &l2);
        // P2: bottom P2→M3, top M2→O, left P2→M2, right M3→O.
        self.coons(&s3[..=n3 - k], &l2, &rev(&s2[k..]), &l3);
    }
}

/// Smallest counts (n_u, n_l, n_d) ≥ the targets (n_d near its target) for which both nose
/// regions split: the upper one (spar cells `up`, divider n_d, upper nose n_u) and the lower
/// one (spar cells `lo`, lower nose n_l, divider n_d).
fn nose_counts(up: usize, lo: usize, tu: usize, tl: usize, td: usize) -> (usize, usize, usize) {
    let mut best = None;
    let mut cost_best = usize::MAX;
    for nu in tu..tu + up + lo + 4 {
        for nl in tl..tl + up + lo + 4 {
            for nd in 2..nu + nl + up + lo {
                if split_ok(up, nd, nu) && split_ok(lo, nl, nd) {
                    let cost = 2 * (nu - tu + nl - tl) + nd.abs_diff(td);
                    if cost < cost_best {
                        cost_best = cost;
                        best = Some((nu, nl, nd));
                    }
                }
            }
        }
    }
    best.expect("counts exist for nz >= 4")
}

/// Smallest tail counts (n_u, n_l) ≥ the targets for which the tail region (rear spar nz
/// cells) splits.
fn tail_counts(nz: usize, tu: usize, tl: usize) -> (usize, usize) {
    let mut best = None;
    let mut cost_best = usize::MAX;
    for nu in tu..tu + nz + 4 {
        for nl in tl..tl + nz + 4 {
            if split_ok(nz, nl, nu) && nu - tu + nl - tl < cost_best {
                cost_best = nu - tu + nl - tl;
                best = Some((nu, nl));
            }
        }
    }
    best.expect("counts exist for nz >= 2")
}

/// Number of cells of the nose and tail surfaces (upper nose, lower nose, nose divider,
/// upper tail, lower tail) for `wing` and `cfg` (module docs).
pub fn contour_counts(wing: &Wing, cfg: &WingBoxConfig) -> [usize; 5] {
    let (nx, nz, _) = cfg.cells();
    let (xf, xr) = (cfg.front_spar, cfg.rear_spar);
    let h = (xr - xf) / nx as f64;
    let sec = &wing.airfoil;
    let target = |len: f64| ((len / h).ceil() as usize).max(2);
    let tu = target(arc(|x| sec.upper_z(x), 0.0, xf));
    let tl = target(arc(|x| sec.lower_z(x), 0.0, xf));
    let km = nz / 2;
    let zm = sec.lower_z(xf) + (sec.upper_z(xf) - sec.lower_z(xf)) * km as f64 / nz as f64;
    let td = target((xf * xf + (zm - sec.upper_z(0.0)).powi(2)).sqrt());
    let (nu, nl, nd) = nose_counts(nz - km, km, tu, tl, td);
    let (ntu, ntl) = tail_counts(
        nz,
        target(arc(|x| sec.upper_z(x), xr, 1.0)),
        target(arc(|x| sec.lower_z(x), xr, 1.0)),
    );
    [nu, nl, nd, ntu, ntl]
}

fn layout(wing: &Wing, cfg: &WingBoxConfig) -> Layout {
    let (nx, nz, _) = cfg.cells();
    let (xf, xr) = (cfg.front_spar, cfg.rear_spar);
    let sec = &wing.airfoil;
    let [nu, nl, nd, ntu, ntl] = contour_counts(wing, cfg);
    let mut lay = Layout {
        pts: Vec::new(),
        every: 0,
        upper: Vec::new(),
        lower: Vec::new(),
        front: Vec::new(),
        rear: Vec::new(),
        rib: Vec::new(),
    };
    let le = lay.push((0.0, sec.upper_z(0.0)));
    let te = lay.push((1.0, 0.5 * (sec.upper_z(1.0) + sec.lower_z(1.0))));
    let xb = |i: usize| xf + (xr - xf) * i as f64 / nx as f64;
    let height = |x: f64, k: usize| {
        let (zl, zu) = (sec.lower_z(x), sec.upper_z(x));
        zl + (zu - zl) * k as f64 / nz as f64
    };
    // The contour: nose (cosine), box, tail (uniform); the spar stations exactly x_f, x_r.
    let surface = |lay: &mut Layout, n_nose: usize, n_tail: usize, upper: bool| {
        let z = |x: f64| {
            if upper {
                sec.upper_z(x)
            } else {
                sec.lower_z(x)
            }
        };
        let mut v = vec![le];
        for i in 1..n_nose {
            let x = xf * (1.0 - (std::f64::consts::FRAC_PI_2 * i as f64 / n_nose as f64).cos());
            v.push(lay.push((x, z(x))));
        }
        for i in 0..=nx {
            v.push(lay.push((xb(i), z(xb(i)))));
        }
        for i in 1..n_tail {
            let x = xr + (1.0 - xr) * i as f64 / n_tail as f64;
            v.push(lay.push((x, z(x))));
        }
        v.push(te);
        v
    };
    lay.upper = surface(&mut lay, nu, ntu, true);
    lay.lower = surface(&mut lay, nl, ntl, false);
    let (fu, fl) = (lay.upper[nu], lay.lower[nl]);
    let (ru, rl) = (lay.upper[nu + nx], lay.lower[nl + nx]);
    let spar = |lay: &mut Layout, x: f64, bottom: usize, top: usize| {
        let mut v = vec![bottom];
        for k in 1..nz {
            v.push(lay.push((x, height(x, k))));
        }
        v.push(top);
        v
    };
    lay.front = spar(&mut lay, xf, fl, fu);
    lay.rear = spar(&mut lay, xr, rl, ru);
    lay.every = lay.pts.len();

    // Box rib: the structured grid of the box mesher.
    let mut grid = vec![vec![usize::MAX; nz + 1]; nx + 1];
    for i in 0..=nx {
        for k in 0..=nz {
            grid[i][k] = match (i, k) {
                (_, 0) => lay.lower[nl + i],
                (_, k) if k == nz => lay.upper[nu + i],
                (0, k) => lay.front[k],
                (i, k) if i == nx => lay.rear[k],
                (i, k) => lay.push((xb(i), height(xb(i), k))),
            };
        }
    }
    for i in 0..nx {
        for k in 0..nz {
            lay.rib.push([
                grid[i][k],
                grid[i][k + 1],
                grid[i + 1][k + 1],
                grid[i + 1][k],
            ]);
        }
    }
    // Nose: two three-cornered regions either side of the divider from the spar's middle
    // node to the leading edge.
    let km = nz / 2;
    let divider = lay.line(lay.front[km], le, nd);
    let spar_down: Vec<usize> = lay.front.iter().rev().copied().collect();
    let upper_nose: Vec<usize> = lay.upper[..=nu].to_vec();
    let lower_nose_back: Vec<usize> = lay.lower[..=nl].iter().rev().copied().collect();
    let divider_back: Vec<usize> = divider.iter().rev().copied().collect();
    // Upper: P0 spar top, P1 spar middle, P2 leading edge.
    lay.triangle(&spar_down[..=nz - km], &divider, &upper_nose);
    // Lower: P0 spar middle, P1 spar bottom, P2 leading edge.
    lay.triangle(&spar_down[nz - km..], &lower_nose_back, &divider_back);
    // Tail: P0 rear spar top, P1 rear spar bottom, P2 trailing edge.
    let rear_down: Vec<usize> = lay.rear.iter().rev().copied().collect();
    let lower_tail: Vec<usize> = lay.lower[nl + nx..].to_vec();
    let upper_tail_back: Vec<usize> = lay.upper[nu + nx..].iter().rev().copied().collect();
    lay.triangle(&rear_down, &lower_tail, &upper_tail_back);
    lay
}

/// Meshes the full-contour box of `wing` with the layout, sizing and density of `cfg`
/// (module docs); sections, node sets and orientation conventions as [`WingBox::new`].
pub fn full_contour(wing: &Wing, cfg: &WingBoxConfig) -> Result<WingBox, WingBoxError> {
    wing.validate()?;
    cfg.validate()?;
    let (nx, nz, ny) = cfg.cells();
    if nz < 4 {
        return Err(WingBoxError::Parameter {
            name: "mesh.height_cells",
            value: nz as f64,
            why: "box.contour = full needs at least 4 cells through the height (mesh.height_cells x mesh.refine)",
        });
    }
    let lay = layout(wing, cfg);
    let nb = cfg.bay_cells * cfg.refine;
    let on_rib = |j: usize| j.is_multiple_of(nb);
    let n_contour = lay.upper.len() + lay.lower.len() - 2;
    let cells = (n_contour - 1 + 2 * nz) * ny + cfg.ribs * lay.rib.len();
    if cells > MAX_CELLS {
        return Err(WingBoxError::Parameter {
            name: "mesh.refine",
            value: cfg.refine as f64,
            why: "mesh would exceed 2 000 000 cells",
        });
    }
    let half = wing.planform.semi_span;
    let mut nodes = Vec::new();
    let mut start = Vec::with_capacity(ny + 1);
    for j in 0..=ny {
        let y = if j == ny {
            half
        } else {
            half * j as f64 / ny as f64
        };
        start.push(nodes.len());
        let count = if on_rib(j) { lay.pts.len() } else { lay.every };
        nodes.extend(
            lay.pts[..count]
                .iter()
                .map(|&(x, z)| wing.surface_point(x, y, z)),
        );
    }
    let id = |j: usize, p: usize| start[j] + p;

    let mut quads = Vec::new();
    let mut cell_section = Vec::new();
    for j in 0..ny {
        for w in lay.upper.windows(2) {
            quads.push([id(j, w[0]), id(j, w[1]), id(j + 1, w[1]), id(j + 1, w[0])]);
            cell_section.push(UPPER_SKIN);
        }
    }
    for j in 0..ny {
        for w in lay.lower.windows(2) {
            quads.push([id(j, w[0]), id(j + 1, w[0]), id(j + 1, w[1]), id(j, w[1])]);
            cell_section.push(LOWER_SKIN);
        }
    }
    for j in 0..ny {
        for w in lay.front.windows(2) {
            quads.push([id(j, w[0]), id(j, w[1]), id(j + 1, w[1]), id(j + 1, w[0])]);
            cell_section.push(FRONT_SPAR);
        }
    }
    for j in 0..ny {
        for w in lay.rear.windows(2) {
            quads.push([id(j, w[0]), id(j + 1, w[0]), id(j + 1, w[1]), id(j, w[1])]);
            cell_section.push(REAR_SPAR);
        }
    }
    // Rib cells counter-clockwise about +y: in (ξ, ζ) the normal's y component is
    // (c − a)_ζ (d − b)_ξ − (c − a)_ξ (d − b)_ζ.
    let oriented: Vec<[usize; 4]> = lay
        .rib
        .iter()
        .map(|&[a, b, c, d]| {
            let (pa, pb, pc, pd) = (lay.pts[a], lay.pts[b], lay.pts[c], lay.pts[d]);
            let ny = (pc.1 - pa.1) * (pd.0 - pb.0) - (pc.0 - pa.0) * (pd.1 - pb.1);
            if ny > 0.0 {
                [a, b, c, d]
            } else {
                [a, d, c, b]
            }
        })
        .collect();
    for r in 0..cfg.ribs {
        let j = r * nb;
        for q in &oriented {
            quads.push(q.map(|p| id(j, p)));
            cell_section.push(FIRST_RIB + r);
        }
    }

    let section = |thickness| Section {
        thickness,
        material: cfg.material,
    };
    let mut sections = vec![
        section(cfg.skin_thickness),
        section(cfg.skin_thickness),
        section(cfg.spar_thickness),
        section(cfg.spar_thickness),
    ];
    let mut section_names: Vec<String> = ["upper_skin", "lower_skin", "front_spar", "rear_spar"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    for r in 0..cfg.ribs {
        sections.push(section(cfg.rib_thickness));
        section_names.push(format!("rib_{}", r + 1));
    }

    // Ring: the contour (lower skin from the leading to the trailing edge, upper skin back),
    // then the spar webs' interior nodes.
    let mut ring_pts: Vec<usize> = lay.lower.clone();
    ring_pts.extend(lay.upper[1..lay.upper.len() - 1].iter().rev());
    ring_pts.extend(&lay.front[1..nz]);
    ring_pts.extend(&lay.rear[1..nz]);
    let stations = (0..=ny)
        .map(|j| Station {
            y: nodes[id(j, ring_pts[0])][1],
            ring: ring_pts.iter().map(|&p| id(j, p)).collect(),
            rib: on_rib(j),
        })
        .collect();
    let plane = |j: usize| -> Vec<usize> {
        let count = if on_rib(j) { lay.pts.len() } else { lay.every };
        (0..count).map(|p| id(j, p)).collect()
    };
    let mesh = Mesh {
        nodes,
        quads,
        cell_section,
        sections,
        section_names,
    };
    Ok(WingBox {
        mesh,
        stations,
        root_nodes: plane(0),
        tip_rib_nodes: plane(ny),
        cells: (nx, nz, ny),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn split_counts() {
        assert!(split_ok(4, 3, 3) && !split_ok(4, 3, 4) && !split_ok(1, 5, 5));
        let (nu, nl, nd) = nose_counts(2, 2, 4, 4, 3);
        assert!(split_ok(2, nd, nu) && split_ok(2, nl, nd) && nu >= 4 && nl >= 4);
        let (tu, tl) = tail_counts(5, 3, 3);
        assert!(split_ok(5, tl, tu) && tu >= 3 && tl >= 3);
    }
}

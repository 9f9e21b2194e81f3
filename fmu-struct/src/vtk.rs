//! VTK output of the shell mesh and its fields for ParaView: one XML unstructured grid
//! (`.vtu`, ASCII; VTK File Formats, "XML File Formats", Kitware VTK User's Guide) per state,
//! and a `.pvd` collection naming each file with its time for a time series.
//!
//! Point data: `displacement` (u_x, u_y, u_z) \[m\] and `rotation` (θ_x, θ_y, θ_z) \[rad\]
//! from a full dof vector (node n's dofs at `6 n .. 6 n + 6`). Cell data: `section_id` (index into
//! [`Mesh::sections`]) and `thickness` \[m\]. Cells are VTK_QUAD (type 9).

use crate::mesh::Mesh;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A VTK file that could not be written.
#[derive(Debug, Error)]
pub enum VtkError {
    /// Writing `path` failed.
    #[error("cannot write VTK file {path}: {source}")]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The operating-system error from creating or writing it.
        source: std::io::Error,
    },
    /// The dof vector does not match the mesh.
    #[error("dof vector of length {got} given for a mesh of {expected} dofs")]
    Length {
        /// Length of the dof vector passed in.
        got: usize,
        /// 6 n_nodes.
        expected: usize,
    },
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> VtkError + '_ {
    move |source| VtkError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The `.vtu` document of `mesh` with the displacement and rotation fields of `u` (or zeros).
pub fn vtu_string(mesh: &Mesh, u: Option<&[f64]>) -> Result<String, VtkError> {
    if let Some(u) = u {
        if u.len() != mesh.dof_count() {
            return Err(VtkError::Length {
                got: u.len(),
                expected: mesh.dof_count(),
            });
        }
    }
    let (np, nc) = (mesh.nodes.len(), mesh.quads.len());
    let mut s = String::with_capacity(200 * np + 100 * nc);
    // Writing into a String cannot fail; the results are ignored deliberately.
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(
        s,
        "<UnstructuredGrid>\n<Piece NumberOfPoints=\"{np}\" NumberOfCells=\"{nc}\">"
    );
    let _ = writeln!(
        s,
        "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for p in &mesh.nodes {
        let _ = writeln!(s, "{:e} {:e} {:e}", p[0], p[1], p[2]);
    }
    let _ = writeln!(s, "</DataArray>\n</Points>\n<Cells>");
    let _ = writeln!(
        s,
        "<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
    );
    for q in &mesh.quads {
        let _ = writeln!(s, "{} {} {} {}", q[0], q[1], q[2], q[3]);
    }
    let _ = writeln!(
        s,
        "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
    );
    for c in 0..nc {
        let _ = write!(s, "{} ", 4 * (c + 1));
    }
    let _ = writeln!(
        s,
        "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">"
    );
    for _ in 0..nc {
        s.push_str("9 ");
    }
    let _ = writeln!(s, "\n</DataArray>\n</Cells>");
    let _ = writeln!(s, "<PointData Vectors=\"displacement\">");
    for (name, off) in [("displacement", 0), ("rotation", 3)] {
        let _ = writeln!(s, "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">");
        for n in 0..np {
            let v = |d: usize| u.map_or(0.0, |u| u[6 * n + off + d]);
            let _ = writeln!(s, "{:e} {:e} {:e}", v(0), v(1), v(2));
        }
        let _ = writeln!(s, "</DataArray>");
    }
    let _ = writeln!(s, "</PointData>\n<CellData Scalars=\"section_id\">");
    let _ = writeln!(
        s,
        "<DataArray type=\"Int32\" Name=\"section_id\" format=\"ascii\">"
    );
    for &c in &mesh.cell_section {
        let _ = write!(s, "{c} ");
    }
    let _ = writeln!(
        s,
        "\n</DataArray>\n<DataArray type=\"Float64\" Name=\"thickness\" format=\"ascii\">"
    );
    for &c in &mesh.cell_section {
        let _ = write!(s, "{:e} ", mesh.sections[c].thickness);
    }
    let _ = writeln!(
        s,
        "\n</DataArray>\n</CellData>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>"
    );
    Ok(s)
}

/// Writes `mesh` with the fields of `u` to the `.vtu` file `path`.
pub fn write_vtu(path: &Path, mesh: &Mesh, u: Option<&[f64]>) -> Result<(), VtkError> {
    let s = vtu_string(mesh, u)?;
    std::fs::write(path, s).map_err(io_err(path))
}

/// A time series in a folder: `step_NNNNNN.vtu` files and the collection `series.pvd`
/// (rewritten after every step, so the folder is a valid series at any point).
#[derive(Debug, Clone)]
pub struct VtkSeries {
    dir: PathBuf,
    entries: Vec<(f64, String)>,
}

impl VtkSeries {
    /// Creates the folder `dir` (and its parents) for a new series.
    pub fn new(dir: &Path) -> Result<Self, VtkError> {
        std::fs::create_dir_all(dir).map_err(io_err(dir))?;
        Ok(VtkSeries {
            dir: dir.to_path_buf(),
            entries: Vec::new(),
        })
    }

    /// The folder of the series.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Number of states written so far.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// The states written so far: time \[s\] and file name, in order.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Continues the series after the states `entries` (a restored run): the next state
    /// gets the file number `entries.len()`.
    pub fn resume_after(&mut self, entries: Vec<(f64, String)>) {
        self.entries = entries;
    }

    /// Whether no state has been written yet.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// Writes the state `u` at time `t` \[s\] and updates `series.pvd`.
    pub fn write(&mut self, t: f64, mesh: &Mesh, u: &[f64]) -> Result<(), VtkError> {
        let file = format!("step_{:06}.vtu", self.entries.len());
        write_vtu(&self.dir.join(&file), mesh, Some(u))?;
        self.entries.push((t, file));
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n",
        );
        for (t, f) in &self.entries {
            let _ = writeln!(
                s,
                "<DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{f}\"/>"
            );
        }
        s.push_str("</Collection>\n</VTKFile>\n");
        let pvd = self.dir.join("series.pvd");
        std::fs::write(&pvd, s).map_err(io_err(&pvd))
    }
}

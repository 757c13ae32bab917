//! VTK XML image data (`.vti`) for ParaView: a velocity field on a uniform grid.
//!
//! `VTKFile type="ImageData" version="1.0" byte_order="LittleEndian"` with
//! `WholeExtent="0 nx-1 0 ny-1 0 nz-1"`, `Origin`, `Spacing` (m) and one `<Piece>` whose
//! `<PointData Vectors="velocity">` holds an ASCII `Float64` array of three components per
//! point, x fastest (the order of [`crate::studies::flow::FlowGrid::points`]), and a scalar
//! `speed` (m/s). ParaView's "Stream Tracer" and "Glyph" filters take it as it is.

use crate::studies::flow::FlowField;
use crate::Result;
use std::fmt::Write as _;
use std::path::Path;

/// The `.vti` document of a flow field.
pub fn flow_document(field: &FlowField) -> String {
    let [nx, ny, nz] = field.grid.dims;
    let o = field.grid.origin;
    let h = field.grid.spacing;
    let extent = format!("0 {} 0 {} 0 {}", nx - 1, ny - 1, nz - 1);
    let mut s = String::new();
    let _ = writeln!(s, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        s,
        "<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(
        s,
        "  <ImageData WholeExtent=\"{extent}\" Origin=\"{:e} {:e} {:e}\" Spacing=\"{h:e} {h:e} {h:e}\">",
        o.x, o.y, o.z
    );
    let _ = writeln!(s, "    <Piece Extent=\"{extent}\">");
    let _ = writeln!(s, "      <PointData Vectors=\"velocity\" Scalars=\"speed\">");
    let _ = writeln!(
        s,
        "        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for u in &field.velocity {
        let _ = writeln!(s, "          {:e} {:e} {:e}", u.x, u.y, u.z);
    }
    let _ = writeln!(s, "        </DataArray>");
    let _ = writeln!(
        s,
        "        <DataArray type=\"Float64\" Name=\"speed\" format=\"ascii\">"
    );
    for u in &field.velocity {
        let _ = writeln!(s, "          {:e}", u.norm());
    }
    let _ = writeln!(s, "        </DataArray>");
    let _ = writeln!(s, "      </PointData>");
    let _ = writeln!(s, "    </Piece>");
    let _ = writeln!(s, "  </ImageData>");
    let _ = writeln!(s, "</VTKFile>");
    s
}

/// Writes [`flow_document`] to `path` atomically.
pub fn write_flow(path: &Path, field: &FlowField) -> Result<()> {
    super::atomic::write(path, flow_document(field).as_bytes())
}

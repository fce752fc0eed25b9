//! The general legacy VTK reader (`# vtk DataFile Version x.y`), ASCII and binary.
//!
//! * **Data sets**: `STRUCTURED_POINTS` (→ [`Lattice`]; `SPACING`, or version 1's
//!   `ASPECT_RATIO`), `STRUCTURED_GRID` and `RECTILINEAR_GRID` (→ [`CurvilinearGrid`]),
//!   `UNSTRUCTURED_GRID` (→ [`UnstructuredMesh`]; `CELLS` in the classic layout `n i j k …`
//!   or version 5.1's `OFFSETS` / `CONNECTIVITY`). `POLYDATA` is refused.
//! * **Attributes**: `POINT_DATA` and `CELL_DATA` sections with `SCALARS` (any number of
//!   components, optional `LOOKUP_TABLE`), `FIELD` arrays, and `VECTORS`, `NORMALS`,
//!   `TEXTURE_COORDINATES`, `TENSORS`, `COLOR_SCALARS`, `LOOKUP_TABLE`, `GLOBAL_IDS`,
//!   `PEDIGREE_IDS` and `METADATA` blocks, which are skipped. A `FIELD` block outside these
//!   sections (data-set field data, e.g. before `POINTS`) is skipped too.
//! * **Numbers**: `unsigned_char`, `char`, `short`, `unsigned_short`, `int`, `unsigned_int`,
//!   `long` and `unsigned_long` (8 bytes in binary files, as VTK writes them on 64-bit
//!   Unix), `vtktypeint64`, `vtktypeuint64`, `vtkIdType` (4 bytes, as VTK writes it),
//!   `float`, `double`; `bit` and string arrays are refused. Binary data is big-endian and
//!   starts on the line after its keyword line.
//! * **Layout**: keywords are case-insensitive and separated by any whitespace, so blank lines
//!   may appear anywhere after the title line (as in `ironProt.vtk`). Lines starting with `#`
//!   are not comments (VTK has none after the first line).
//!
//! Locations in errors are lines in ASCII files and byte offsets in binary ones.

use std::path::Path;

use tetcloud_geom::DVec3;

use super::cursor::Cursor;
use crate::arrays::{
    check_cells, check_dims, check_points, normalize_lattice, point_values, structured_cell_count,
    structured_cells, Centering, Picked, Selector,
};
use crate::binary::{parse_sample, to_f64, to_i64, to_points, Endian};
use crate::dataset::{CurvilinearGrid, Dataset, Lattice, SampleType, UnstructuredMesh};
use crate::error::{Ctx, Format, Location, Problem, ReadError};

const SUPPORTED_TYPES: &str = "the number types are unsigned_char, char, short, unsigned_short, \
                               int, unsigned_int, long, unsigned_long, vtktypeint64, \
                               vtktypeuint64, vtkIdType, float and double";

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    StructuredPoints,
    StructuredGrid,
    Rectilinear,
    Unstructured,
}

/// What the geometry sections have read so far.
#[derive(Default)]
struct Geometry {
    dims: Option<([usize; 3], Location)>,
    origin: Option<DVec3>,
    spacing: Option<DVec3>,
    points: Option<(Vec<DVec3>, Location)>,
    coords: [Option<Vec<f64>>; 3],
    /// Offsets (with a leading 0) and connectivity.
    cells: Option<(Vec<usize>, Vec<i64>, Location)>,
    types: Option<(Vec<i64>, Location)>,
}

struct Reader<'a> {
    c: Cursor<'a>,
    kind: Kind,
    geometry: Geometry,
    /// The current attribute section, with its declared count and location.
    section: Option<(Centering, usize, Location)>,
    sections: Vec<(Centering, usize, Location)>,
}

/// Reads a legacy VTK file already in memory (see the module doc); `value` names the array.
pub(crate) fn parse_legacy(
    data: &[u8],
    path: &Path,
    value: Option<&str>,
) -> Result<Dataset, ReadError> {
    let ctx = Ctx::new(path, Format::LegacyVtk);
    let mut c = Cursor::new(data, false, ctx);
    let first = c.line_rest();
    let first = first.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(first);
    if !first.starts_with(b"# vtk DataFile") {
        return Err(ctx.unexpected(
            Location::Line(1),
            "the first line \"# vtk DataFile Version x.y\"",
            format!("{:?}", shorten(first)),
        ));
    }
    let _title = c.line_rest();
    let (mode, at) = c.token("ASCII or BINARY")?;
    if mode.eq_ignore_ascii_case("binary") {
        c.binary = true;
    } else if !mode.eq_ignore_ascii_case("ascii") {
        return Err(c.unexpected(at, "ASCII or BINARY", &format!("{mode:?}")));
    }
    c.keyword("DATASET")?;
    let (kind, at) = c.token("the data set type")?;
    let kind = match kind.to_ascii_uppercase().as_str() {
        "STRUCTURED_POINTS" => Kind::StructuredPoints,
        "STRUCTURED_GRID" => Kind::StructuredGrid,
        "RECTILINEAR_GRID" => Kind::Rectilinear,
        "UNSTRUCTURED_GRID" => Kind::Unstructured,
        "POLYDATA" => {
            return Err(ctx.unsupported(
                at,
                "the data set type POLYDATA (points, lines and surfaces)",
                "tetcloud reads the volume types STRUCTURED_POINTS, STRUCTURED_GRID, \
                 RECTILINEAR_GRID and UNSTRUCTURED_GRID",
            ))
        }
        other => {
            return Err(ctx.unexpected(
                at,
                "STRUCTURED_POINTS, STRUCTURED_GRID, RECTILINEAR_GRID or UNSTRUCTURED_GRID",
                format!("{other:?}"),
            ))
        }
    };
    let mut r = Reader {
        c,
        kind,
        geometry: Geometry::default(),
        section: None,
        sections: Vec::new(),
    };
    let mut selector = Selector::new(value);
    while let Some((keyword, at)) = r.c.try_token() {
        r.section_keyword(keyword, at, &mut selector)?;
    }
    let picked = selector.finish(&ctx)?;
    r.finish(picked)
}

/// The first 60 bytes of a line, for messages.
fn shorten(text: &[u8]) -> String {
    let s = String::from_utf8_lossy(&text[..text.len().min(60)]).into_owned();
    if text.len() > 60 {
        format!("{s}…")
    } else {
        s
    }
}

impl<'a> Reader<'a> {
    fn section_keyword(
        &mut self,
        keyword: &str,
        at: Location,
        selector: &mut Selector<'_>,
    ) -> Result<(), ReadError> {
        let upper = keyword.to_ascii_uppercase();
        if self.geometry_keyword(&upper, at)? {
            return Ok(());
        }
        let geometry_ok = |kinds: &[Kind]| kinds.contains(&self.kind);
        match upper.as_str() {
            "CELLS" if geometry_ok(&[Kind::Unstructured]) => self.cells(at)?,
            "CELL_TYPES" if geometry_ok(&[Kind::Unstructured]) => {
                let n = self.c.count("the number of cell types")?;
                let types = self.ints(SampleType::I32, n as u64, "CELL_TYPES")?;
                self.geometry.types = Some((types, at));
            }
            "POINT_DATA" | "CELL_DATA" => {
                let n = self.c.count("the number of tuples")?;
                let centering = if upper == "POINT_DATA" {
                    Centering::Point
                } else {
                    Centering::Cell
                };
                if let Some(expected) = self.known_count(centering) {
                    if n != expected {
                        return Err(self.c.err(
                            at,
                            Problem::CountMismatch {
                                what: format!(
                                    "{upper} (the number of {})",
                                    if centering == Centering::Point {
                                        "points"
                                    } else {
                                        "cells"
                                    }
                                ),
                                expected: expected as u64,
                                found: n as u64,
                            },
                        ));
                    }
                }
                self.section = Some((centering, n, at));
                self.sections.push((centering, n, at));
            }
            "FIELD" => self.field(selector)?,
            "METADATA" => self.c.skip_metadata(),
            _ if self.section.is_some() => self.attribute(&upper, keyword, at, selector)?,
            _ => {
                return Err(self.c.unexpected(
                    at,
                    self.expected_keywords(),
                    &format!("{keyword:?}"),
                ))
            }
        }
        Ok(())
    }

    /// `DIMENSIONS`, `ORIGIN`, `SPACING` / `ASPECT_RATIO`, `POINTS` and `*_COORDINATES`, where
    /// the data set type has them; `false` for any other keyword.
    fn geometry_keyword(&mut self, upper: &str, at: Location) -> Result<bool, ReadError> {
        let geometry_ok = |kinds: &[Kind]| kinds.contains(&self.kind);
        match upper {
            "DIMENSIONS"
                if geometry_ok(&[
                    Kind::StructuredPoints,
                    Kind::StructuredGrid,
                    Kind::Rectilinear,
                ]) =>
            {
                let mut d = [0u64; 3];
                for (k, v) in d.iter_mut().enumerate() {
                    *v = self.c.number(["nx", "ny", "nz"][k])?;
                }
                let dims = check_dims(&self.c.ctx, at, d, "DIMENSIONS")?;
                self.geometry.dims = Some((dims, at));
            }
            "ORIGIN" if geometry_ok(&[Kind::StructuredPoints]) => {
                self.geometry.origin = Some(self.vec3("an origin coordinate")?);
            }
            "SPACING" | "ASPECT_RATIO" if geometry_ok(&[Kind::StructuredPoints]) => {
                self.geometry.spacing = Some(self.vec3("a spacing")?);
            }
            "POINTS" if geometry_ok(&[Kind::StructuredGrid, Kind::Unstructured]) => {
                let n = self.c.count("the number of points")?;
                let ty = self.number_type()?;
                let coords = self
                    .values(ty, (n as u64).saturating_mul(3), true, "POINTS")?
                    .unwrap_or_default();
                let points = to_points(&coords);
                check_points(&self.c.ctx, at, &points)?;
                self.geometry.points = Some((points, at));
            }
            "X_COORDINATES" | "Y_COORDINATES" | "Z_COORDINATES"
                if geometry_ok(&[Kind::Rectilinear]) =>
            {
                let axis = usize::from(upper.as_bytes()[0] - b'X');
                let n = self.c.count("the number of coordinates")?;
                let ty = self.number_type()?;
                let v = self.values(ty, n as u64, true, upper)?.unwrap_or_default();
                if let Some(index) = v.iter().position(|x| !x.is_finite()) {
                    return Err(self.c.err(
                        at,
                        Problem::NonFinite {
                            what: "coordinate",
                            index,
                            text: v[index].to_string(),
                        },
                    ));
                }
                self.geometry.coords[axis] = Some(v);
            }
            _ => return Ok(false),
        }
        Ok(true)
    }

    /// The number of points or cells the geometry read so far defines, if it does.
    fn known_count(&self, centering: Centering) -> Option<usize> {
        let g = &self.geometry;
        match (self.kind, centering) {
            (Kind::Unstructured, Centering::Point) => g.points.as_ref().map(|p| p.0.len()),
            (Kind::Unstructured, Centering::Cell) => g
                .types
                .as_ref()
                .map(|t| t.0.len())
                .or_else(|| g.cells.as_ref().map(|c| c.0.len() - 1)),
            (_, Centering::Point) => g.dims.map(|(d, _)| d.iter().product()),
            (_, Centering::Cell) => g.dims.map(|(d, _)| structured_cell_count(d)),
        }
    }

    fn expected_keywords(&self) -> &'static str {
        match self.kind {
            Kind::StructuredPoints => {
                "DIMENSIONS, ORIGIN, SPACING, ASPECT_RATIO, FIELD, POINT_DATA or CELL_DATA"
            }
            Kind::StructuredGrid => "DIMENSIONS, POINTS, FIELD, POINT_DATA or CELL_DATA",
            Kind::Rectilinear => {
                "DIMENSIONS, X_COORDINATES, Y_COORDINATES, Z_COORDINATES, FIELD, POINT_DATA or \
                 CELL_DATA"
            }
            Kind::Unstructured => "POINTS, CELLS, CELL_TYPES, FIELD, POINT_DATA or CELL_DATA",
        }
    }

    fn vec3(&mut self, what: &str) -> Result<DVec3, ReadError> {
        Ok(DVec3::new(
            self.c.number(what)?,
            self.c.number(what)?,
            self.c.number(what)?,
        ))
    }

    /// A VTK number type name.
    fn number_type(&mut self) -> Result<SampleType, ReadError> {
        let (t, at) = self.c.token("a number type")?;
        Ok(match t.to_ascii_lowercase().as_str() {
            "unsigned_char" => SampleType::U8,
            "char" | "signed_char" => SampleType::I8,
            "short" => SampleType::I16,
            "unsigned_short" => SampleType::U16,
            "int" | "vtkidtype" => SampleType::I32,
            "unsigned_int" => SampleType::U32,
            "long" | "vtktypeint64" => SampleType::I64,
            "unsigned_long" | "vtktypeuint64" => SampleType::U64,
            "float" => SampleType::F32,
            "double" => SampleType::F64,
            "bit" | "string" | "utf8_string" | "variant" => {
                return Err(self.c.ctx.unsupported(
                    at,
                    format!("the array type {t:?}"),
                    SUPPORTED_TYPES,
                ))
            }
            _ => {
                return Err(self.c.unexpected(
                    at,
                    "a number type (unsigned_char, short, int, float, double, …)",
                    &format!("{t:?}"),
                ))
            }
        })
    }

    /// A capacity for `count` ASCII numbers: no more than the tokens the rest of the file can
    /// hold, so a corrupt count cannot allocate more than the file's size.
    fn capacity(&self, count: u64) -> usize {
        let left = (self.c.data.len() - self.c.pos) / 2 + 1;
        usize::try_from(count).map_or(left, |c| c.min(left))
    }

    /// `count` numbers of type `ty`, as `f64` when `decode`, skipped otherwise.
    fn values(
        &mut self,
        ty: SampleType,
        count: u64,
        decode: bool,
        what: &str,
    ) -> Result<Option<Vec<f64>>, ReadError> {
        if self.c.binary {
            self.c.next_line()?;
            let bytes = self.c.take(
                count.saturating_mul(ty.size() as u64),
                &format!("{what} ({count} values of {})", ty.name()),
            )?;
            return Ok(decode.then(|| to_f64(bytes, ty, Endian::Big)));
        }
        let mut out = Vec::with_capacity(if decode { self.capacity(count) } else { 0 });
        for _ in 0..count {
            let (t, at) = self.c.token(what)?;
            let v = parse_sample(t, ty).ok_or_else(|| {
                self.c
                    .unexpected(at, &format!("a number in {what}"), &format!("{t:?}"))
            })?;
            if decode {
                out.push(v);
            }
        }
        Ok(decode.then_some(out))
    }

    /// `count` integers of type `ty` (binary) or integer tokens (ASCII).
    fn ints(&mut self, ty: SampleType, count: u64, what: &str) -> Result<Vec<i64>, ReadError> {
        if self.c.binary {
            self.c.next_line()?;
            let at = self.c.here();
            let bytes = self.c.take(
                count.saturating_mul(ty.size() as u64),
                &format!("{what} ({count} values of {})", ty.name()),
            )?;
            return to_i64(bytes, ty, Endian::Big).ok_or_else(|| {
                self.c.unexpected(
                    at,
                    &format!("integers in {what}"),
                    &format!("{} data", ty.name()),
                )
            });
        }
        let mut out = Vec::with_capacity(self.capacity(count));
        for _ in 0..count {
            let (t, at) = self.c.token(what)?;
            out.push(t.parse().map_err(|_| {
                self.c
                    .unexpected(at, &format!("an integer in {what}"), &format!("{t:?}"))
            })?);
        }
        Ok(out)
    }

    /// `CELLS n size` in the classic layout, or `CELLS n+1 m` + `OFFSETS` + `CONNECTIVITY`.
    fn cells(&mut self, at: Location) -> Result<(), ReadError> {
        let n = self.c.count("the number of cells")?;
        let size = self.c.count("the size of the cell list")?;
        if self.c.peek_is("OFFSETS") {
            self.c.keyword("OFFSETS")?;
            let ty = self.number_type()?;
            let raw = self.ints(ty, n as u64, "OFFSETS")?;
            self.c.keyword("CONNECTIVITY")?;
            let ty = self.number_type()?;
            let conn = self.ints(ty, size as u64, "CONNECTIVITY")?;
            let mut offsets = Vec::with_capacity(raw.len());
            for (k, &o) in raw.iter().enumerate() {
                let prev = offsets.last().copied().unwrap_or(0);
                match usize::try_from(o) {
                    Ok(o) if o <= conn.len() && (k > 0 || o == 0) && o >= prev => offsets.push(o),
                    _ => {
                        return Err(self.c.unexpected(
                            at,
                            &format!(
                                "OFFSETS starting at 0 and growing up to {} (the connectivity \
                                 size)",
                                conn.len()
                            ),
                            &format!("offset {o} at position {k}"),
                        ))
                    }
                }
            }
            if offsets.is_empty() {
                offsets.push(0);
            }
            if offsets.last() != Some(&conn.len()) {
                return Err(self.c.err(
                    at,
                    Problem::CountMismatch {
                        what: "the last cell offset (the connectivity size)".to_owned(),
                        expected: conn.len() as u64,
                        found: offsets.last().copied().unwrap_or(0) as u64,
                    },
                ));
            }
            self.geometry.cells = Some((offsets, conn, at));
            return Ok(());
        }
        let list = self.ints(SampleType::I32, size as u64, "CELLS")?;
        let mut offsets = Vec::with_capacity(n.min(list.len()) + 1);
        let mut conn = Vec::with_capacity(list.len());
        offsets.push(0);
        let mut k = 0usize;
        for cell in 0..n {
            let count = list.get(k).copied().and_then(|c| usize::try_from(c).ok());
            let Some(count) = count.filter(|&c| c < list.len() - k) else {
                return Err(self.c.err(
                    at,
                    Problem::CountMismatch {
                        what: format!(
                            "the size of the cell list (CELLS {n} {size}) up to cell {cell}"
                        ),
                        expected: size as u64,
                        found: (k as u64 + 1).saturating_add(count.unwrap_or(0) as u64),
                    },
                ));
            };
            conn.extend_from_slice(&list[k + 1..k + 1 + count]);
            offsets.push(conn.len());
            k += 1 + count;
        }
        if k != size {
            return Err(self.c.err(
                at,
                Problem::CountMismatch {
                    what: format!("the size of the cell list of {n} cells"),
                    expected: k as u64,
                    found: size as u64,
                },
            ));
        }
        self.geometry.cells = Some((offsets, conn, at));
        Ok(())
    }

    /// `FIELD name n` and its `n` arrays `name components tuples type` + data.
    fn field(&mut self, selector: &mut Selector<'_>) -> Result<(), ReadError> {
        let _name = self.c.token("the field's name")?;
        let n = self.c.count("the number of field arrays")?;
        for _ in 0..n {
            let (name, at) = self.c.token("a field array's name")?;
            if name == "NULL_ARRAY" {
                continue;
            }
            let components = self.c.count("the number of components")?;
            let tuples = self.c.count("the number of tuples")?;
            let ty = self.number_type()?;
            let count = (components as u64).saturating_mul(tuples as u64);
            let decode = self
                .section
                .is_some_and(|(c, _, _)| selector.wants(name, components, c));
            let values = self.values(ty, count, decode, &format!("the field array {name:?}"))?;
            if let (Some(values), Some((centering, _, _))) = (values, self.section) {
                selector.offer(Picked {
                    name: name.to_owned(),
                    sample_type: ty,
                    values,
                    centering,
                    at,
                });
            }
            if self.c.peek_is("METADATA") {
                self.c.keyword("METADATA")?;
                self.c.skip_metadata();
            }
        }
        Ok(())
    }

    /// An attribute keyword inside `POINT_DATA` / `CELL_DATA`.
    fn attribute(
        &mut self,
        upper: &str,
        keyword: &str,
        at: Location,
        selector: &mut Selector<'_>,
    ) -> Result<(), ReadError> {
        let Some((centering, n, _)) = self.section else {
            return Ok(());
        };
        let n = n as u64;
        match upper {
            "SCALARS" => {
                let (name, _) = self.c.token("the scalars' name")?;
                let ty = self.number_type()?;
                // An optional component count on the same line.
                let rest = self.c.line_tail();
                let components: usize = if rest.is_empty() {
                    1
                } else {
                    rest.parse().map_err(|_| {
                        self.c.unexpected(
                            at,
                            "a number of components (1 to 4)",
                            &format!("{rest:?}"),
                        )
                    })?
                };
                if self.c.peek_is("LOOKUP_TABLE") {
                    self.c.keyword("LOOKUP_TABLE")?;
                    self.c.token("the lookup table's name")?;
                }
                let decode = selector.wants(name, components, centering);
                let what = format!("the scalars {name:?}");
                let values = self.values(ty, n.saturating_mul(components as u64), decode, &what)?;
                if let Some(values) = values {
                    selector.offer(Picked {
                        name: name.to_owned(),
                        sample_type: ty,
                        values,
                        centering,
                        at,
                    });
                }
            }
            "VECTORS" | "NORMALS" | "TENSORS" | "TENSORS6" => {
                let (name, _) = self.c.token("the array's name")?;
                let ty = self.number_type()?;
                let components: u64 = match upper {
                    "TENSORS" => 9,
                    "TENSORS6" => 6,
                    _ => 3,
                };
                selector.wants(name, components as usize, centering);
                self.values(ty, n.saturating_mul(components), false, keyword)?;
            }
            "TEXTURE_COORDINATES" => {
                let (name, _) = self.c.token("the array's name")?;
                let dim = self.c.count("the texture dimension")?;
                let ty = self.number_type()?;
                selector.wants(name, dim, centering);
                self.values(ty, n.saturating_mul(dim as u64), false, keyword)?;
            }
            "COLOR_SCALARS" => {
                let (name, _) = self.c.token("the array's name")?;
                let k = self.c.count("the number of colour components")?;
                selector.wants(name, k, centering);
                let ty = if self.c.binary {
                    SampleType::U8
                } else {
                    SampleType::F32
                };
                self.values(ty, n.saturating_mul(k as u64), false, keyword)?;
            }
            "LOOKUP_TABLE" => {
                let _name = self.c.token("the lookup table's name")?;
                let size = self.c.count("the lookup table's size")?;
                let ty = if self.c.binary {
                    SampleType::U8
                } else {
                    SampleType::F32
                };
                self.values(ty, (size as u64).saturating_mul(4), false, keyword)?;
            }
            "GLOBAL_IDS" | "PEDIGREE_IDS" => {
                let _name = self.c.token("the array's name")?;
                let ty = self.number_type()?;
                self.values(ty, n, false, keyword)?;
            }
            _ => {
                return Err(self.c.unexpected(
                    at,
                    "an attribute (SCALARS, FIELD, VECTORS, NORMALS, …) or POINT_DATA / \
                     CELL_DATA",
                    &format!("{keyword:?}"),
                ))
            }
        }
        Ok(())
    }

    /// Builds the data set once the whole file is read.
    fn finish(self, picked: Picked) -> Result<Dataset, ReadError> {
        let ctx = self.c.ctx;
        let g = self.geometry;
        let (num_points, num_cells) = match self.kind {
            Kind::StructuredPoints | Kind::StructuredGrid | Kind::Rectilinear => {
                let (dims, _) = g.dims.ok_or_else(|| need(&ctx, "DIMENSIONS"))?;
                (dims.iter().product::<usize>(), structured_cell_count(dims))
            }
            Kind::Unstructured => (
                g.points
                    .as_ref()
                    .ok_or_else(|| need(&ctx, "POINTS"))?
                    .0
                    .len(),
                g.types
                    .as_ref()
                    .ok_or_else(|| need(&ctx, "CELL_TYPES"))?
                    .0
                    .len(),
            ),
        };
        // Sections declared before the geometry that defines their count.
        for &(centering, n, at) in &self.sections {
            let (expected, what) = match centering {
                Centering::Point => (num_points, "POINT_DATA (the number of points)"),
                Centering::Cell => (num_cells, "CELL_DATA (the number of cells)"),
            };
            if n != expected {
                return Err(ctx.err(
                    at,
                    Problem::CountMismatch {
                        what: what.to_owned(),
                        expected: expected as u64,
                        found: n as u64,
                    },
                ));
            }
        }
        match self.kind {
            Kind::StructuredPoints => finish_lattice(&ctx, g, picked),
            Kind::StructuredGrid | Kind::Rectilinear => {
                finish_structured(&ctx, self.kind, g, picked)
            }
            Kind::Unstructured => finish_unstructured(&ctx, g, picked),
        }
    }
}

fn need(ctx: &Ctx<'_>, what: &str) -> ReadError {
    ctx.unexpected(
        Location::File,
        format!("a {what} section"),
        "the end of the file",
    )
}

fn finish_lattice(ctx: &Ctx<'_>, g: Geometry, picked: Picked) -> Result<Dataset, ReadError> {
    let (dims, at) = g.dims.ok_or_else(|| need(ctx, "DIMENSIONS"))?;
    let (name, sample_type) = (picked.name.clone(), picked.sample_type);
    let num_points = dims.iter().product();
    let (mut values, value_location) =
        point_values(ctx, picked, num_points, structured_cell_count(dims), || {
            structured_cells(dims)
        })?;
    let (origin, spacing, flipped) = normalize_lattice(
        ctx,
        at,
        dims,
        g.origin.unwrap_or(DVec3::ZERO),
        g.spacing.unwrap_or(DVec3::ONE),
        &mut values,
    )?;
    Ok(Dataset::Lattice(Lattice {
        dims,
        origin,
        spacing,
        values,
        value_name: name,
        sample_type,
        value_location,
        flipped,
        path: ctx.path.to_owned(),
    }))
}

fn finish_structured(
    ctx: &Ctx<'_>,
    kind: Kind,
    g: Geometry,
    picked: Picked,
) -> Result<Dataset, ReadError> {
    let (dims, at) = g.dims.ok_or_else(|| need(ctx, "DIMENSIONS"))?;
    let num_points = dims.iter().product();
    let points = if kind == Kind::StructuredGrid {
        let (points, at) = g.points.ok_or_else(|| need(ctx, "POINTS"))?;
        if points.len() != num_points {
            return Err(ctx.err(
                at,
                Problem::CountMismatch {
                    what: "POINTS (the product of DIMENSIONS)".to_owned(),
                    expected: num_points as u64,
                    found: points.len() as u64,
                },
            ));
        }
        points
    } else {
        rectilinear_points(ctx, at, dims, g.coords)?
    };
    let (name, sample_type) = (picked.name.clone(), picked.sample_type);
    let (values, value_location) =
        point_values(ctx, picked, num_points, structured_cell_count(dims), || {
            structured_cells(dims)
        })?;
    Ok(Dataset::Curvilinear(CurvilinearGrid {
        dims,
        points,
        values,
        value_name: name,
        sample_type,
        value_location,
        path: ctx.path.to_owned(),
    }))
}

fn finish_unstructured(ctx: &Ctx<'_>, g: Geometry, picked: Picked) -> Result<Dataset, ReadError> {
    let (points, _) = g.points.ok_or_else(|| need(ctx, "POINTS"))?;
    let (offsets, conn, at) = g.cells.ok_or_else(|| need(ctx, "CELLS"))?;
    let (types, types_at) = g.types.ok_or_else(|| need(ctx, "CELL_TYPES"))?;
    if types.len() != offsets.len() - 1 {
        return Err(ctx.err(
            types_at,
            Problem::CountMismatch {
                what: "CELL_TYPES (the number of cells in CELLS)".to_owned(),
                expected: (offsets.len() - 1) as u64,
                found: types.len() as u64,
            },
        ));
    }
    let (connectivity, cell_types) = check_cells(ctx, at, points.len(), &conn, &offsets, &types)?;
    let (name, sample_type) = (picked.name.clone(), picked.sample_type);
    let (values, value_location) = point_values(ctx, picked, points.len(), types.len(), || {
        offsets.windows(2).map(|w| {
            connectivity[w[0]..w[1]]
                .iter()
                .map(|&p| p as usize)
                .collect()
        })
    })?;
    Ok(Dataset::Mesh(UnstructuredMesh {
        points,
        connectivity,
        offsets,
        cell_types,
        values,
        value_name: name,
        sample_type,
        value_location,
        path: ctx.path.to_owned(),
    }))
}

/// The points of a rectilinear grid from its three coordinate lists.
fn rectilinear_points(
    ctx: &Ctx<'_>,
    at: Location,
    dims: [usize; 3],
    coords: [Option<Vec<f64>>; 3],
) -> Result<Vec<DVec3>, ReadError> {
    let mut axes: [Vec<f64>; 3] = Default::default();
    for (axis, c) in coords.into_iter().enumerate() {
        let name = ["X_COORDINATES", "Y_COORDINATES", "Z_COORDINATES"][axis];
        let c = c.ok_or_else(|| {
            ctx.unexpected(
                Location::File,
                format!("a {name} section"),
                "the end of the file",
            )
        })?;
        if c.len() != dims[axis] {
            return Err(ctx.err(
                at,
                Problem::CountMismatch {
                    what: format!("{name} (DIMENSIONS)"),
                    expected: dims[axis] as u64,
                    found: c.len() as u64,
                },
            ));
        }
        axes[axis] = c;
    }
    let mut points = Vec::with_capacity(dims.iter().product());
    for &z in &axes[2] {
        for &y in &axes[1] {
            for &x in &axes[0] {
                points.push(DVec3::new(x, y, z));
            }
        }
    }
    Ok(points)
}

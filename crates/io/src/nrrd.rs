//! NRRD volumes (Teem's "nearly raw raster data"): the `NRRD000x` magic line, `field: value`
//! header lines, `#` comments, and the data after the first blank line (attached `.nrrd`) or
//! in the file named by `data file:` (detached `.nhdr`, relative to the header's directory).
//!
//! * **Fields used**: `type` (`uint8`/`uchar`/`unsigned char`, `int8`/`signed char`,
//!   `int16`/`short`, `uint16`/`ushort`, `int32`/`int`, `uint32`/`uint`, `float`, `double`,
//!   and their other Teem spellings), `dimension` and `sizes` (3, or 4 with a leading axis of
//!   size 1, such as a one-component "vector" axis), `encoding` (`raw`, `gzip`/`gz`,
//!   `ascii`/`text`/`txt`), `endian` (needed for multi-byte raw or gzip data), `spacings`,
//!   `space directions` (axis-aligned only: a negative direction flips the axis, see
//!   [`Lattice::spacing`]), `space origin`, `content` (the value's name), `data file`,
//!   `byte skip` (including `-1`, data at the end of a raw file) and `line skip`. Without
//!   `spacings` or `space directions` the spacing is 1; without `space origin` the origin is
//!   0.
//! * **Refused, with the reason**: other dimensions, 64-bit integers and `block` types,
//!   `bzip2` and `hex` encodings, rotated or sheared `space directions`, `data file: LIST` and
//!   file-name patterns (multi-file data), a data size that does not match `sizes` × type.
//! * Other fields (`kinds`, `centers`, `units`, `space`, …) are read past and ignored.
//!
//! Errors about the header name its line; errors about the data name the data file and the
//! byte offset.

use std::io::Read;
use std::path::Path;

use tetcloud_geom::DVec3;

use crate::arrays::{check_dims, first_non_finite, normalize_lattice};
use crate::binary::{parse_sample, to_f64, Endian};
use crate::dataset::{Dataset, Lattice, SampleType, ValueLocation};
use crate::error::{Ctx, Format, Location, Problem, ReadError};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Raw,
    Gzip,
    Ascii,
}

/// The parsed header fields that matter, with the line each came from.
#[derive(Default)]
struct Header {
    ty: Option<(SampleType, Location)>,
    dimension: Option<(usize, Location)>,
    sizes: Option<(Vec<u64>, Location)>,
    spacings: Option<(Vec<f64>, Location)>,
    directions: Option<(Vec<Option<[f64; 3]>>, Location)>,
    origin: Option<([f64; 3], Location)>,
    encoding: Option<Encoding>,
    endian: Option<Endian>,
    data_file: Option<(String, Location)>,
    byte_skip: i64,
    line_skip: u64,
    content: Option<String>,
}

/// Reads a NRRD file already in memory (see the module doc).
pub(crate) fn parse_nrrd(data: &[u8], path: &Path) -> Result<Dataset, ReadError> {
    let ctx = Ctx::new(path, Format::Nrrd);
    let (header, data_start) = parse_header(&ctx, data)?;
    let (ty, ty_at) = header.ty.ok_or_else(|| missing(&ctx, "type"))?;
    let (dimension, dim_at) = header.dimension.ok_or_else(|| missing(&ctx, "dimension"))?;
    let (sizes, sizes_at) = header.sizes.clone().ok_or_else(|| missing(&ctx, "sizes"))?;
    if sizes.len() != dimension {
        return Err(ctx.err(
            sizes_at,
            Problem::CountMismatch {
                what: "the number of sizes (dimension)".to_owned(),
                expected: dimension as u64,
                found: sizes.len() as u64,
            },
        ));
    }
    // The first spatial axis: 0, or 1 after a leading axis of size 1.
    let first = match (dimension, sizes.first()) {
        (3, _) => 0,
        (4, Some(1)) => 1,
        _ => {
            return Err(ctx.unsupported(
                dim_at,
                format!("dimension {dimension} with sizes {sizes:?}"),
                "tetcloud reads 3-D scalar volumes: dimension 3, or 4 with a leading axis of \
                 size 1",
            ))
        }
    };
    let dims = check_dims(
        &ctx,
        sizes_at,
        [sizes[first], sizes[first + 1], sizes[first + 2]],
        "sizes",
    )?;
    let spacing = spacing(&ctx, &header, dimension, first)?;
    let origin = header.origin.map_or(DVec3::ZERO, |(o, _)| DVec3::from(o));
    let encoding = header.encoding.ok_or_else(|| missing(&ctx, "encoding"))?;
    let endian = match header.endian {
        Some(e) => e,
        None if ty.size() == 1 || encoding == Encoding::Ascii => Endian::Little,
        None => {
            return Err(ctx.unexpected(
                ty_at,
                format!(
                    "an \"endian\" field for {}-byte {} data",
                    ty.size(),
                    ty.name()
                ),
                "none",
            ))
        }
    };
    let layout = Layout {
        header_path: path,
        encoding,
        endian,
        ty,
        dims,
        origin,
        spacing,
    };
    // The data: attached after the header, or in the data file.
    match &header.data_file {
        None => finish(&header, &ctx, data, data_start, &layout),
        Some((name, at)) => {
            if name == "LIST" || name.contains('%') || name.split_whitespace().count() > 1 {
                return Err(ctx.unsupported(
                    *at,
                    format!("the data file {name:?} (data in several files)"),
                    "tetcloud reads one data file",
                ));
            }
            let data_path = path.parent().unwrap_or(Path::new("")).join(name);
            let data_ctx = Ctx::new(&data_path, Format::Nrrd);
            // A device or FIFO (`/dev/zero`, `/dev/stdin`) would be read forever.
            let meta = std::fs::metadata(&data_path).map_err(|e| data_ctx.io(e))?;
            if !meta.is_file() {
                return Err(ctx.unsupported(
                    *at,
                    format!("the data file {name:?}, which is not a regular file"),
                    "tetcloud reads data from a regular file",
                ));
            }
            let bytes = std::fs::read(&data_path).map_err(|e| data_ctx.io(e))?;
            finish(&header, &data_ctx, &bytes, 0, &layout)
        }
    }
}

/// How the samples are stored and placed.
struct Layout<'a> {
    /// The header's file (the data may be in another).
    header_path: &'a Path,
    encoding: Encoding,
    endian: Endian,
    ty: SampleType,
    dims: [usize; 3],
    origin: DVec3,
    spacing: DVec3,
}

fn missing(ctx: &Ctx<'_>, field: &str) -> ReadError {
    ctx.unexpected(
        Location::File,
        format!("a \"{field}\" field in the header"),
        "none",
    )
}

/// Decodes the data in `file[start..]` and builds the lattice.
fn finish(
    header: &Header,
    ctx: &Ctx<'_>,
    file: &[u8],
    start: usize,
    layout: &Layout<'_>,
) -> Result<Dataset, ReadError> {
    let &Layout {
        header_path,
        encoding,
        endian,
        ty,
        dims,
        origin,
        spacing,
    } = layout;
    let count = dims.iter().product::<usize>();
    // `line skip` counts lines of the (encoded) data file.
    let mut start = start;
    for _ in 0..header.line_skip {
        match file[start..].iter().position(|&b| b == b'\n') {
            Some(k) => start += k + 1,
            None => {
                return Err(ctx.unexpected(
                    Location::Byte(start as u64),
                    format!("{} lines to skip (line skip)", header.line_skip),
                    "the end of the file",
                ))
            }
        }
    }
    let needed = (count as u64).saturating_mul(ty.size() as u64);
    let what = format!(
        "the data ({} × {} × {} samples of {})",
        dims[0],
        dims[1],
        dims[2],
        ty.name()
    );
    let mut values = match encoding {
        Encoding::Ascii => ascii_values(ctx, &file[start..], start, count, ty)?,
        Encoding::Raw | Encoding::Gzip => {
            let decoded;
            let (bytes, base) = if encoding == Encoding::Gzip {
                let mut out = Vec::with_capacity(needed.min(8 * file.len() as u64) as usize);
                // Inflate no more than the data can use, so that a small file cannot expand
                // into all of memory (a gzip bomb).
                let limit = needed
                    .saturating_add(header.byte_skip.max(0) as u64)
                    .saturating_add(1);
                flate2::read::MultiGzDecoder::new(&file[start..])
                    .take(limit)
                    .read_to_end(&mut out)
                    .map_err(|e| {
                        ctx.err(
                            Location::Byte(start as u64),
                            Problem::Decode {
                                what: "the gzip data".to_owned(),
                                message: e.to_string(),
                            },
                        )
                    })?;
                if out.len() as u64 == limit {
                    return Err(ctx.unexpected(
                        Location::Byte(start as u64),
                        format!("{needed} bytes of {what} after decompression"),
                        "more",
                    ));
                }
                decoded = out;
                (&decoded[..], None)
            } else {
                (&file[start..], Some(start))
            };
            let skip = match header.byte_skip {
                -1 if encoding == Encoding::Raw => bytes.len().saturating_sub(needed as usize),
                -1 => {
                    return Err(ctx.unsupported(
                        Location::File,
                        "byte skip: -1 with gzip encoding",
                        "byte skip -1 (data at the end) works with raw encoding only",
                    ))
                }
                s => usize::try_from(s).map_err(|_| {
                    ctx.unexpected(Location::File, "a byte skip of -1 or more", s.to_string())
                })?,
            };
            let at = Location::Byte((base.unwrap_or(0) + skip.min(bytes.len())) as u64);
            let available = bytes.len().saturating_sub(skip) as u64;
            if available < needed {
                return Err(ctx.err(
                    at,
                    Problem::Truncated {
                        what,
                        needed,
                        available,
                    },
                ));
            }
            if available > needed {
                return Err(ctx.err(
                    at,
                    Problem::CountMismatch {
                        what: format!(
                            "the bytes of {what}{}",
                            if encoding == Encoding::Gzip {
                                " after decompression"
                            } else {
                                ""
                            }
                        ),
                        expected: needed,
                        found: available,
                    },
                ));
            }
            to_f64(&bytes[skip..skip + needed as usize], ty, endian)
        }
    };
    if let Some(index) = first_non_finite(ty, &values) {
        return Err(ctx.err(
            Location::Byte(start as u64),
            Problem::NonFinite {
                what: "value",
                index,
                text: values[index].to_string(),
            },
        ));
    }
    let (origin, spacing, flipped) =
        normalize_lattice(ctx, Location::File, dims, origin, spacing, &mut values)?;
    Ok(Dataset::Lattice(Lattice {
        dims,
        origin,
        spacing,
        values,
        value_name: header.content.clone().unwrap_or_else(|| "value".to_owned()),
        sample_type: ty,
        value_location: ValueLocation::Points,
        flipped,
        path: header_path.to_owned(),
    }))
}

fn ascii_values(
    ctx: &Ctx<'_>,
    text: &[u8],
    offset: usize,
    count: usize,
    ty: SampleType,
) -> Result<Vec<f64>, ReadError> {
    let mut values = Vec::with_capacity(count.min(text.len() / 2 + 1));
    let mut pos = 0;
    for token in text.split(|b| b.is_ascii_whitespace() || *b == b',') {
        let at = offset + pos;
        pos += token.len() + 1;
        if token.is_empty() {
            continue;
        }
        if values.len() == count {
            return Err(ctx.err(
                Location::Byte(at as u64),
                Problem::CountMismatch {
                    what: "the number of ASCII samples (the product of sizes)".to_owned(),
                    expected: count as u64,
                    found: count as u64 + 1,
                },
            ));
        }
        let v = std::str::from_utf8(token)
            .ok()
            .and_then(|t| parse_sample(t, ty))
            .ok_or_else(|| {
                ctx.unexpected(
                    Location::Byte(at as u64),
                    "a number",
                    format!("{:?}", String::from_utf8_lossy(token)),
                )
            })?;
        values.push(v);
    }
    if values.len() < count {
        return Err(ctx.err(
            Location::Byte((offset + text.len()) as u64),
            Problem::CountMismatch {
                what: "the number of ASCII samples (the product of sizes)".to_owned(),
                expected: count as u64,
                found: values.len() as u64,
            },
        ));
    }
    Ok(values)
}

/// The spacing of the three spatial axes from `space directions`, else `spacings`, else 1.
fn spacing(
    ctx: &Ctx<'_>,
    header: &Header,
    dimension: usize,
    first: usize,
) -> Result<DVec3, ReadError> {
    if let Some((dirs, at)) = &header.directions {
        if dirs.len() != dimension {
            return Err(ctx.err(
                *at,
                Problem::CountMismatch {
                    what: "the number of space directions (dimension)".to_owned(),
                    expected: dimension as u64,
                    found: dirs.len() as u64,
                },
            ));
        }
        let mut s = [0.0; 3];
        for axis in 0..3 {
            let Some(v) = dirs[first + axis] else {
                return Err(ctx.unexpected(
                    *at,
                    format!("a direction vector for spatial axis {}", first + axis),
                    "none",
                ));
            };
            let off_axis = (0..3).any(|c| c != axis && v[c] != 0.0);
            if off_axis {
                return Err(ctx.unsupported(
                    *at,
                    format!(
                        "the space direction ({},{},{}) of axis {} (a rotated, sheared or \
                         permuted lattice)",
                        v[0],
                        v[1],
                        v[2],
                        first + axis
                    ),
                    "tetcloud reads axis-aligned lattices: axis i's direction has only its i-th \
                     component non-zero",
                ));
            }
            s[axis] = v[axis];
        }
        return Ok(DVec3::from(s));
    }
    if let Some((sp, at)) = &header.spacings {
        if sp.len() != dimension {
            return Err(ctx.err(
                *at,
                Problem::CountMismatch {
                    what: "the number of spacings (dimension)".to_owned(),
                    expected: dimension as u64,
                    found: sp.len() as u64,
                },
            ));
        }
        return Ok(DVec3::new(sp[first], sp[first + 1], sp[first + 2]));
    }
    Ok(DVec3::ONE)
}

/// Parses the header; returns it and the offset where attached data starts.
fn parse_header(ctx: &Ctx<'_>, data: &[u8]) -> Result<(Header, usize), ReadError> {
    let mut h = Header::default();
    let mut pos = 0usize;
    let mut line_no = 0u64;
    loop {
        if pos >= data.len() {
            break;
        }
        let rest = &data[pos..];
        let len = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        let raw = &rest[..len];
        pos += (len + 1).min(rest.len());
        line_no += 1;
        let at = Location::Line(line_no);
        let line = std::str::from_utf8(raw)
            .map_err(|_| ctx.unexpected(at, "a header line of text", "non-UTF-8 bytes"))?
            .trim_end_matches('\r');
        if line_no == 1 {
            let line = line.trim_start_matches('\u{FEFF}');
            if !(line.len() == 8 && line.starts_with("NRRD000")) {
                return Err(ctx.unexpected(at, "the magic line \"NRRD000x\"", format!("{line:?}")));
            }
            continue;
        }
        if line.trim().is_empty() {
            break;
        }
        if line.starts_with('#') {
            continue;
        }
        // `key:=value` lines are key/value pairs, not fields.
        if line.contains(":=") && !line.contains(": ") {
            continue;
        }
        let Some((field, value)) = line.split_once(": ").or_else(|| line.split_once(':')) else {
            return Err(ctx.unexpected(at, "a \"field: value\" line", format!("{line:?}")));
        };
        field_line(
            ctx,
            &mut h,
            &field.trim().to_ascii_lowercase(),
            value.trim(),
            at,
        )?;
    }
    Ok((h, pos))
}

fn field_line(
    ctx: &Ctx<'_>,
    h: &mut Header,
    field: &str,
    value: &str,
    at: Location,
) -> Result<(), ReadError> {
    let bad = |expected: &str| {
        ctx.unexpected(
            at,
            format!("{expected} for \"{field}\""),
            format!("{value:?}"),
        )
    };
    match field {
        "type" => h.ty = Some((sample_type(ctx, value, at)?, at)),
        "dimension" => h.dimension = Some((value.parse().map_err(|_| bad("an integer"))?, at)),
        "sizes" => {
            let sizes: Result<Vec<u64>, _> = value.split_whitespace().map(str::parse).collect();
            h.sizes = Some((sizes.map_err(|_| bad("whole numbers"))?, at));
        }
        "spacings" => {
            let s: Result<Vec<f64>, _> = value.split_whitespace().map(str::parse).collect();
            h.spacings = Some((s.map_err(|_| bad("numbers"))?, at));
        }
        "space directions" => {
            let mut dirs = Vec::new();
            for part in vectors(value) {
                if part == "none" {
                    dirs.push(None);
                } else {
                    dirs.push(Some(
                        vector(&part).ok_or_else(|| bad("vectors (x,y,z) or none"))?,
                    ));
                }
            }
            h.directions = Some((dirs, at));
        }
        "space origin" => {
            let parts = vectors(value);
            let v = match parts.as_slice() {
                [one] => vector(one),
                _ => None,
            };
            h.origin = Some((v.ok_or_else(|| bad("one vector (x,y,z)"))?, at));
        }
        "encoding" => {
            h.encoding = Some(match value.to_ascii_lowercase().as_str() {
                "raw" => Encoding::Raw,
                "gzip" | "gz" => Encoding::Gzip,
                "ascii" | "text" | "txt" => Encoding::Ascii,
                other => {
                    return Err(ctx.unsupported(
                        at,
                        format!("the encoding {other:?}"),
                        "the encodings are raw, gzip and ascii",
                    ))
                }
            });
        }
        "endian" => {
            h.endian = Some(match value.to_ascii_lowercase().as_str() {
                "little" => Endian::Little,
                "big" => Endian::Big,
                _ => return Err(bad("little or big")),
            });
        }
        "data file" | "datafile" => h.data_file = Some((value.to_owned(), at)),
        "byte skip" => h.byte_skip = value.parse().map_err(|_| bad("an integer"))?,
        "line skip" => h.line_skip = value.parse().map_err(|_| bad("a whole number"))?,
        "content" => h.content = Some(value.to_owned()),
        _ => {}
    }
    Ok(())
}

/// The NRRD type names (Teem's spellings) for the supported types.
fn sample_type(ctx: &Ctx<'_>, value: &str, at: Location) -> Result<SampleType, ReadError> {
    Ok(match value.to_ascii_lowercase().as_str() {
        "uchar" | "unsigned char" | "uint8" | "uint8_t" => SampleType::U8,
        "signed char" | "int8" | "int8_t" => SampleType::I8,
        "short" | "short int" | "signed short" | "signed short int" | "int16" | "int16_t" => {
            SampleType::I16
        }
        "ushort" | "unsigned short" | "unsigned short int" | "uint16" | "uint16_t" => {
            SampleType::U16
        }
        "int" | "signed int" | "int32" | "int32_t" => SampleType::I32,
        "uint" | "unsigned int" | "uint32" | "uint32_t" => SampleType::U32,
        "float" => SampleType::F32,
        "double" => SampleType::F64,
        other => {
            return Err(ctx.unsupported(
                at,
                format!("the type {other:?}"),
                "the types are int8, uint8, int16, uint16, int32, uint32, float and double",
            ))
        }
    })
}

/// The parts of a `space directions` / `space origin` value: `(x,y,z)` groups and `none`.
fn vectors(value: &str) -> Vec<String> {
    let mut parts = Vec::new();
    let mut rest = value.trim();
    while !rest.is_empty() {
        if let Some(inner) = rest.strip_prefix('(') {
            let end = inner.find(')').unwrap_or(inner.len());
            parts.push(format!("({})", &inner[..end]));
            rest = inner.get(end + 1..).unwrap_or("").trim_start();
        } else {
            let end = rest.find(char::is_whitespace).unwrap_or(rest.len());
            parts.push(rest[..end].to_owned());
            rest = rest[end..].trim_start();
        }
    }
    parts
}

/// `(x,y,z)` as numbers.
fn vector(part: &str) -> Option<[f64; 3]> {
    let inner = part.strip_prefix('(')?.strip_suffix(')')?;
    let v: Vec<f64> = inner
        .split(',')
        .map(|c| c.trim().parse().ok())
        .collect::<Option<_>>()?;
    <[f64; 3]>::try_from(v).ok()
}

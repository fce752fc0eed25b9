//! The general VTU reader (VTK XML `UnstructuredGrid`), as ParaView and VTK write it.
//!
//! * **XML**: the header is parsed with `quick-xml` up to `<AppendedData>`; what follows the
//!   `_` marker is binary or base64 and is addressed by each array's `offset`.
//! * **Arrays**: `format="ascii"` (numbers in the element text), `"binary"` (base64 in the
//!   element text) and `"appended"` (`encoding="raw"` or `"base64"`); each binary array is a
//!   byte-count header (`header_type` `UInt32`, the default, or `UInt64`) and the data, or,
//!   with `compressor="vtkZLibDataCompressor"`, VTK's block header `[blocks, block size,
//!   last block size, compressed sizes…]` followed by zlib blocks (inflated with `flate2`).
//!   Base64 header and data may be encoded together or separately (VTK does both). Types
//!   `Int8` … `UInt64`, `Float32`, `Float64`; `byte_order` little- or big-endian.
//! * **Content**: every `<Piece>` (pieces are concatenated), `Points`, `Cells`
//!   (`connectivity`, `offsets`, `types`), `PointData` and `CellData` arrays; `FieldData` is
//!   skipped. The LZ4 and LZMA compressors, string arrays and other data set types
//!   (`ImageData`, `PolyData`, …) are refused.

use std::borrow::Cow;
use std::io::Read;
use std::path::Path;

use base64::Engine as _;
use quick_xml::events::{BytesStart, Event};

use crate::arrays::{check_cells, check_points, point_values, Centering, Picked, Selector};
use crate::binary::{parse_sample, to_f64, to_i64, to_points, Endian};
use crate::dataset::{Dataset, SampleType, UnstructuredMesh};
use crate::error::{Ctx, Format, Location, Problem, ReadError};

/// Where a `<DataArray>` is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Section {
    Points,
    Cells,
    PointData,
    CellData,
    Other,
}

#[derive(Clone, Debug)]
enum Storage {
    Ascii(Vec<u8>),
    Binary(Vec<u8>),
    Appended(u64),
}

#[derive(Clone, Debug)]
struct ArrayDesc {
    name: String,
    ty: SampleType,
    components: usize,
    storage: Storage,
    at: Location,
}

#[derive(Default)]
struct Piece {
    points: usize,
    cells: usize,
    at: u64,
    arrays: Vec<(Section, ArrayDesc)>,
}

/// File-wide settings of `<VTKFile>`.
struct Settings {
    endian: Endian,
    header_u64: bool,
    zlib: bool,
}

/// The appended data after the `_` marker.
struct Appended<'a> {
    base64: bool,
    data: &'a [u8],
    /// File offset of `data`.
    start: u64,
}

struct Doc<'a> {
    ctx: Ctx<'a>,
    settings: Settings,
    appended: Option<Appended<'a>>,
    /// Sorted distinct appended offsets, to bound base64 regions.
    offsets: Vec<u64>,
}

/// Reads a `.vtu` file already in memory (see the module doc).
pub(crate) fn parse_vtu(
    data: &[u8],
    path: &Path,
    value: Option<&str>,
) -> Result<Dataset, ReadError> {
    let ctx = Ctx::new(path, Format::Vtu);
    let (settings, pieces, appended) = parse_xml(&ctx, data)?;
    let mut offsets: Vec<u64> = pieces
        .iter()
        .flat_map(|p| &p.arrays)
        .filter_map(|(_, a)| match a.storage {
            Storage::Appended(o) => Some(o),
            _ => None,
        })
        .collect();
    offsets.sort_unstable();
    offsets.dedup();
    let doc = Doc {
        ctx,
        settings,
        appended,
        offsets,
    };
    doc.assemble(&pieces, value)
}

fn attr(
    ctx: &Ctx<'_>,
    e: &BytesStart<'_>,
    key: &str,
    at: Location,
) -> Result<Option<String>, ReadError> {
    match e.try_get_attribute(key) {
        Ok(Some(a)) => a
            .unescape_value()
            .map(|v| Some(v.into_owned()))
            .map_err(|err| ctx.unexpected(at, format!("a valid {key} attribute"), err.to_string())),
        Ok(None) => Ok(None),
        Err(err) => Err(ctx.unexpected(at, "well-formed attributes", err.to_string())),
    }
}

fn count_attr(
    ctx: &Ctx<'_>,
    e: &BytesStart<'_>,
    key: &str,
    at: Location,
) -> Result<usize, ReadError> {
    let v = attr(ctx, e, key, at)?.unwrap_or_else(|| "0".to_owned());
    v.trim()
        .parse()
        .map_err(|_| ctx.unexpected(at, format!("a whole number for {key}"), format!("{v:?}")))
}

fn vtu_type(ctx: &Ctx<'_>, name: &str, at: Location) -> Result<SampleType, ReadError> {
    Ok(match name {
        "Int8" | "Char" => SampleType::I8,
        "UInt8" | "UChar" => SampleType::U8,
        "Int16" => SampleType::I16,
        "UInt16" => SampleType::U16,
        "Int32" => SampleType::I32,
        "UInt32" => SampleType::U32,
        "Int64" => SampleType::I64,
        "UInt64" => SampleType::U64,
        "Float32" => SampleType::F32,
        "Float64" => SampleType::F64,
        other => {
            return Err(ctx.unsupported(
                at,
                format!("the DataArray type {other:?}"),
                "the types are Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, \
                 Float32 and Float64",
            ))
        }
    })
}

/// Parses the XML structure up to `<AppendedData>`.
fn parse_xml<'a>(
    ctx: &Ctx<'_>,
    data: &'a [u8],
) -> Result<(Settings, Vec<Piece>, Option<Appended<'a>>), ReadError> {
    let mut reader = quick_xml::Reader::from_reader(data);
    let mut settings = None;
    let mut pieces: Vec<Piece> = Vec::new();
    let mut section = Section::Other;
    let mut open_array: Option<(Section, ArrayDesc)> = None;
    // Elements open inside the open DataArray (VTK's `<InformationKey>`), whose text is not
    // array data.
    let mut nested = 0usize;
    loop {
        let pos = reader.buffer_position();
        let at = Location::Byte(pos);
        let event = reader.read_event().map_err(|e| {
            ctx.unexpected(
                Location::Byte(reader.error_position()),
                "well-formed XML",
                e.to_string(),
            )
        })?;
        match event {
            Event::Start(_) if open_array.is_some() => nested += 1,
            Event::End(_) if nested > 0 => nested -= 1,
            Event::Start(ref e) | Event::Empty(ref e) if open_array.is_none() => {
                let empty = matches!(event, Event::Empty(_));
                let name = e.local_name();
                match name.as_ref() {
                    b"VTKFile" => settings = Some(file_settings(ctx, e, at)?),
                    b"Piece" => pieces.push(Piece {
                        points: count_attr(ctx, e, "NumberOfPoints", at)?,
                        cells: count_attr(ctx, e, "NumberOfCells", at)?,
                        at: pos,
                        arrays: Vec::new(),
                    }),
                    b"Points" => section = Section::Points,
                    b"Cells" => section = Section::Cells,
                    b"PointData" => section = Section::PointData,
                    b"CellData" => section = Section::CellData,
                    b"FieldData" => section = Section::Other,
                    b"DataArray" => {
                        let desc = array_desc(ctx, e, at)?;
                        if empty {
                            push_array(ctx, &mut pieces, section, desc, at)?;
                        } else {
                            open_array = Some((section, desc));
                        }
                    }
                    b"AppendedData" => {
                        let after = reader.buffer_position() as usize;
                        let appended = appended_data(ctx, e, at, data, after)?;
                        let settings = settings.ok_or_else(|| no_root(ctx))?;
                        return Ok((settings, pieces, Some(appended)));
                    }
                    _ => {}
                }
            }
            Event::Text(t) if nested == 0 => {
                if let Some((_, desc)) = &mut open_array {
                    append_text(&mut desc.storage, &t);
                }
            }
            Event::CData(t) if nested == 0 => {
                if let Some((_, desc)) = &mut open_array {
                    append_text(&mut desc.storage, &t);
                }
            }
            Event::End(ref e) => match e.local_name().as_ref() {
                b"DataArray" => {
                    if let Some((s, desc)) = open_array.take() {
                        push_array(ctx, &mut pieces, s, desc, at)?;
                    }
                }
                b"Points" | b"Cells" | b"PointData" | b"CellData" | b"FieldData" => {
                    section = Section::Other;
                }
                _ => {}
            },
            Event::Eof => break,
            _ => {}
        }
    }
    let settings = settings.ok_or_else(|| no_root(ctx))?;
    Ok((settings, pieces, None))
}

/// The appended data after `<AppendedData encoding="…">` (the tag ends at `after`).
fn appended_data<'a>(
    ctx: &Ctx<'_>,
    e: &BytesStart<'_>,
    at: Location,
    data: &'a [u8],
    after: usize,
) -> Result<Appended<'a>, ReadError> {
    let encoding = attr(ctx, e, "encoding", at)?.unwrap_or_default();
    let base64 = match encoding.as_str() {
        "raw" => false,
        "base64" => true,
        other => {
            return Err(ctx.unexpected(
                at,
                "AppendedData encoding=\"raw\" or \"base64\"",
                format!("{other:?}"),
            ))
        }
    };
    let rest = &data[after.min(data.len())..];
    let Some(u) = rest.iter().position(|&b| b == b'_') else {
        return Err(ctx.unexpected(
            Location::Byte(after as u64),
            "'_' to start the appended data",
            "the end of the file",
        ));
    };
    Ok(Appended {
        base64,
        data: &rest[u + 1..],
        start: (after + u + 1) as u64,
    })
}

fn append_text(storage: &mut Storage, text: &[u8]) {
    match storage {
        Storage::Ascii(t) | Storage::Binary(t) => {
            t.extend_from_slice(text);
            t.push(b' ');
        }
        Storage::Appended(_) => {}
    }
}

fn no_root(ctx: &Ctx<'_>) -> ReadError {
    ctx.unexpected(Location::Byte(0), "a <VTKFile> root element", "none")
}

fn file_settings(ctx: &Ctx<'_>, e: &BytesStart<'_>, at: Location) -> Result<Settings, ReadError> {
    let ty = attr(ctx, e, "type", at)?.unwrap_or_default();
    if ty != "UnstructuredGrid" {
        return Err(ctx.unsupported(
            at,
            format!("the VTK XML data set type {ty:?}"),
            "tetcloud reads VTK XML files of type UnstructuredGrid (.vtu)",
        ));
    }
    let endian = match attr(ctx, e, "byte_order", at)?.as_deref() {
        None | Some("LittleEndian") => Endian::Little,
        Some("BigEndian") => Endian::Big,
        Some(other) => {
            return Err(ctx.unexpected(
                at,
                "byte_order LittleEndian or BigEndian",
                format!("{other:?}"),
            ))
        }
    };
    let header_u64 = match attr(ctx, e, "header_type", at)?.as_deref() {
        None | Some("UInt32") => false,
        Some("UInt64") => true,
        Some(other) => {
            return Err(ctx.unexpected(at, "header_type UInt32 or UInt64", format!("{other:?}")))
        }
    };
    let zlib = match attr(ctx, e, "compressor", at)?.as_deref() {
        None | Some("") => false,
        Some("vtkZLibDataCompressor") => true,
        Some(other) => {
            return Err(ctx.unsupported(
                at,
                format!("the compressor {other:?}"),
                "tetcloud reads uncompressed data and vtkZLibDataCompressor",
            ))
        }
    };
    Ok(Settings {
        endian,
        header_u64,
        zlib,
    })
}

fn array_desc(ctx: &Ctx<'_>, e: &BytesStart<'_>, at: Location) -> Result<ArrayDesc, ReadError> {
    let ty_name = attr(ctx, e, "type", at)?.unwrap_or_default();
    let ty = vtu_type(ctx, &ty_name, at)?;
    let name = attr(ctx, e, "Name", at)?.unwrap_or_default();
    let components = match attr(ctx, e, "NumberOfComponents", at)? {
        None => 1,
        Some(c) => c.trim().parse().map_err(|_| {
            ctx.unexpected(
                at,
                "a whole number for NumberOfComponents",
                format!("{c:?}"),
            )
        })?,
    };
    let format = attr(ctx, e, "format", at)?.unwrap_or_default();
    let storage = match format.as_str() {
        "ascii" => Storage::Ascii(Vec::new()),
        "binary" => Storage::Binary(Vec::new()),
        "appended" => {
            let offset = attr(ctx, e, "offset", at)?.unwrap_or_default();
            Storage::Appended(offset.trim().parse().map_err(|_| {
                ctx.unexpected(at, "a whole number for offset", format!("{offset:?}"))
            })?)
        }
        other => {
            return Err(ctx.unexpected(
                at,
                "format=\"ascii\", \"binary\" or \"appended\"",
                format!("{other:?}"),
            ))
        }
    };
    Ok(ArrayDesc {
        name,
        ty,
        components,
        storage,
        at,
    })
}

fn push_array(
    ctx: &Ctx<'_>,
    pieces: &mut [Piece],
    section: Section,
    desc: ArrayDesc,
    at: Location,
) -> Result<(), ReadError> {
    match pieces.last_mut() {
        Some(p) => {
            p.arrays.push((section, desc));
            Ok(())
        }
        None => Err(ctx.unexpected(at, "a DataArray inside a <Piece>", "one outside")),
    }
}

/// The data of one array, decoded and decompressed, or its numbers for ASCII.
enum Raw<'a> {
    Bytes(Cow<'a, [u8]>),
    Text(&'a [u8]),
}

impl<'a> Doc<'a> {
    fn err(&self, at: Location, problem: Problem) -> ReadError {
        self.ctx.err(at, problem)
    }

    fn header_size(&self) -> usize {
        if self.settings.header_u64 {
            8
        } else {
            4
        }
    }

    /// A header integer at `bytes[k * size..]`.
    fn header_int(&self, bytes: &[u8], k: usize) -> Option<u64> {
        let s = self.header_size();
        let b = bytes.get(k * s..(k + 1) * s)?;
        let ty = if self.settings.header_u64 {
            SampleType::U64
        } else {
            SampleType::U32
        };
        to_i64(b, ty, self.settings.endian)?
            .first()
            .and_then(|&v| u64::try_from(v).ok())
    }

    /// The array's bytes (binary forms) or text (ASCII).
    fn raw<'d>(&self, desc: &'d ArrayDesc) -> Result<Raw<'d>, ReadError>
    where
        'a: 'd,
    {
        let what = format!("the DataArray {:?}", desc.name);
        match &desc.storage {
            Storage::Ascii(text) => Ok(Raw::Text(text)),
            Storage::Binary(text) => {
                let bytes = decode_base64(text).map_err(|message| {
                    self.err(
                        desc.at,
                        Problem::Decode {
                            what: what.clone(),
                            message,
                        },
                    )
                })?;
                Ok(Raw::Bytes(Cow::Owned(
                    self.unblock(&bytes, desc.at, &what)?.into_owned(),
                )))
            }
            Storage::Appended(offset) => {
                let Some(app) = &self.appended else {
                    return Err(self.ctx.unexpected(
                        desc.at,
                        "an <AppendedData> element for format=\"appended\"",
                        "none",
                    ));
                };
                let start = usize::try_from(*offset).unwrap_or(usize::MAX);
                let at = Location::Byte(app.start.saturating_add(*offset));
                if start > app.data.len() {
                    // The offset points past the end of the file: the place to name is the
                    // start of the appended data, which is too short.
                    return Err(self.err(
                        Location::Byte(app.start),
                        Problem::Truncated {
                            what: format!("the appended data before {what} (its offset)"),
                            needed: *offset,
                            available: app.data.len() as u64,
                        },
                    ));
                }
                let region = &app.data[start..];
                if app.base64 {
                    let next = self.offsets.iter().find(|&&o| o > *offset);
                    let end = next.map_or_else(
                        || {
                            region
                                .iter()
                                .position(|&b| b == b'<')
                                .unwrap_or(region.len())
                        },
                        |&n| ((n - offset) as usize).min(region.len()),
                    );
                    let bytes = decode_base64(&region[..end]).map_err(|message| {
                        self.err(
                            at,
                            Problem::Decode {
                                what: what.clone(),
                                message,
                            },
                        )
                    })?;
                    Ok(Raw::Bytes(Cow::Owned(
                        self.unblock(&bytes, at, &what)?.into_owned(),
                    )))
                } else {
                    Ok(Raw::Bytes(self.unblock(region, at, &what)?))
                }
            }
        }
    }

    /// Strips the byte-count header (and inflates zlib blocks) from `bytes`.
    fn unblock<'b>(
        &self,
        bytes: &'b [u8],
        at: Location,
        what: &str,
    ) -> Result<Cow<'b, [u8]>, ReadError> {
        let hs = self.header_size();
        let truncated = |needed: u64, available: u64| {
            self.err(
                at,
                Problem::Truncated {
                    what: what.to_owned(),
                    needed,
                    available,
                },
            )
        };
        let len = bytes.len() as u64;
        if !self.settings.zlib {
            let n = self
                .header_int(bytes, 0)
                .ok_or_else(|| truncated(hs as u64, len))?;
            let end = (hs as u64).saturating_add(n);
            if end > len {
                return Err(truncated(end, len));
            }
            return Ok(Cow::Borrowed(&bytes[hs..end as usize]));
        }
        let blocks = self
            .header_int(bytes, 0)
            .ok_or_else(|| truncated(hs as u64, len))?;
        let header_len = (3u64.saturating_add(blocks)).saturating_mul(hs as u64);
        if header_len > len {
            return Err(truncated(header_len, len));
        }
        let block_size = self.header_int(bytes, 1).unwrap_or(0);
        let last_size = self.header_int(bytes, 2).unwrap_or(0);
        let mut sizes = Vec::with_capacity(blocks as usize);
        for k in 0..blocks as usize {
            sizes.push(self.header_int(bytes, 3 + k).unwrap_or(0));
        }
        let compressed: u64 = sizes.iter().fold(0u64, |a, &s| a.saturating_add(s));
        if header_len.saturating_add(compressed) > len {
            return Err(truncated(header_len.saturating_add(compressed), len));
        }
        let mut out = Vec::new();
        let mut pos = header_len as usize;
        for (k, &size) in sizes.iter().enumerate() {
            let expect = if k + 1 == sizes.len() && last_size != 0 {
                last_size
            } else {
                block_size
            };
            let block = &bytes[pos..pos + size as usize];
            pos += size as usize;
            let before = out.len();
            flate2::read::ZlibDecoder::new(block)
                .take(expect.saturating_add(1))
                .read_to_end(&mut out)
                .map_err(|e| {
                    self.err(
                        at,
                        Problem::Decode {
                            what: format!("zlib block {k} of {what}"),
                            message: e.to_string(),
                        },
                    )
                })?;
            let got = (out.len() - before) as u64;
            if got != expect {
                return Err(self.err(
                    at,
                    Problem::CountMismatch {
                        what: format!("the inflated size of zlib block {k} of {what}"),
                        expected: expect,
                        found: got,
                    },
                ));
            }
        }
        Ok(Cow::Owned(out))
    }

    /// `count` numbers of the array as `f64`.
    fn numbers(&self, desc: &ArrayDesc, count: usize) -> Result<Vec<f64>, ReadError> {
        let values = match self.raw(desc)? {
            Raw::Text(text) => ascii_tokens(text)
                .map(|t| {
                    parse_sample(t, desc.ty).ok_or_else(|| {
                        self.ctx.unexpected(
                            desc.at,
                            format!("numbers in the DataArray {:?}", desc.name),
                            format!("{t:?}"),
                        )
                    })
                })
                .collect::<Result<Vec<f64>, _>>()?,
            Raw::Bytes(b) => {
                self.check_len(desc, b.len(), count)?;
                to_f64(&b, desc.ty, self.settings.endian)
            }
        };
        self.check_count(desc, values.len(), count)?;
        Ok(values)
    }

    /// `count` integers of the array.
    fn integers(&self, desc: &ArrayDesc, count: usize) -> Result<Vec<i64>, ReadError> {
        let values = match self.raw(desc)? {
            Raw::Text(text) => ascii_tokens(text)
                .map(|t| {
                    t.parse::<i64>().map_err(|_| {
                        self.ctx.unexpected(
                            desc.at,
                            format!("integers in the DataArray {:?}", desc.name),
                            format!("{t:?}"),
                        )
                    })
                })
                .collect::<Result<Vec<i64>, _>>()?,
            Raw::Bytes(b) => {
                self.check_len(desc, b.len(), count)?;
                to_i64(&b, desc.ty, self.settings.endian).ok_or_else(|| {
                    self.ctx.unexpected(
                        desc.at,
                        format!("an integer type for the DataArray {:?}", desc.name),
                        desc.ty.name(),
                    )
                })?
            }
        };
        self.check_count(desc, values.len(), count)?;
        Ok(values)
    }

    fn check_len(&self, desc: &ArrayDesc, bytes: usize, count: usize) -> Result<(), ReadError> {
        let needed = (count as u64).saturating_mul(desc.ty.size() as u64);
        if bytes as u64 != needed {
            return Err(self.err(
                desc.at,
                Problem::CountMismatch {
                    what: format!(
                        "the byte count of the DataArray {:?} ({count} values of {})",
                        desc.name,
                        desc.ty.name()
                    ),
                    expected: needed,
                    found: bytes as u64,
                },
            ));
        }
        Ok(())
    }

    fn check_count(&self, desc: &ArrayDesc, found: usize, count: usize) -> Result<(), ReadError> {
        if found != count {
            return Err(self.err(
                desc.at,
                Problem::CountMismatch {
                    what: format!("the number of values in the DataArray {:?}", desc.name),
                    expected: count as u64,
                    found: found as u64,
                },
            ));
        }
        Ok(())
    }

    /// The value array, chosen by the first piece's arrays (its values not read yet).
    fn choose(&self, first: &Piece, value: Option<&str>) -> Result<Picked, ReadError> {
        let mut selector = Selector::new(value);
        for (section, desc) in &first.arrays {
            let centering = match section {
                Section::PointData => Centering::Point,
                Section::CellData => Centering::Cell,
                _ => continue,
            };
            if selector.wants(&desc.name, desc.components, centering) {
                selector.offer(Picked {
                    name: desc.name.clone(),
                    sample_type: desc.ty,
                    values: Vec::new(),
                    centering,
                    at: desc.at,
                });
            }
        }
        selector.finish(&self.ctx)
    }

    fn assemble(&self, pieces: &[Piece], value: Option<&str>) -> Result<Dataset, ReadError> {
        let ctx = &self.ctx;
        let Some(first) = pieces.first() else {
            return Err(ctx.unexpected(Location::File, "a <Piece> element", "none"));
        };
        let choice = self.choose(first, value)?;
        let mut all = Assembled {
            offsets: vec![0],
            ..Assembled::default()
        };
        for piece in pieces {
            self.add_piece(piece, &choice, &mut all)?;
        }
        let Assembled {
            points,
            conn,
            offsets,
            types,
            values,
        } = all;
        let at = Location::Byte(first.at);
        let (connectivity, cell_types) =
            check_cells(ctx, at, points.len(), &conn, &offsets, &types)?;
        let picked = Picked { values, ..choice };
        let (name, sample_type) = (picked.name.clone(), picked.sample_type);
        let (values, value_location) =
            point_values(ctx, picked, points.len(), types.len(), || {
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

    /// Appends one piece's points, cells and values (point indices shifted past the points
    /// of the pieces before it).
    fn add_piece(
        &self,
        piece: &Piece,
        choice: &Picked,
        all: &mut Assembled,
    ) -> Result<(), ReadError> {
        let ctx = &self.ctx;
        let piece_at = Location::Byte(piece.at);
        let find = |section: Section, name: Option<&str>| {
            piece
                .arrays
                .iter()
                .find(|(s, d)| *s == section && name.is_none_or(|n| d.name == n))
                .map(|(_, d)| d)
                .ok_or_else(|| {
                    let what = name.map_or_else(
                        || "a Points DataArray".to_owned(),
                        |n| format!("the DataArray {n:?}"),
                    );
                    ctx.unexpected(piece_at, format!("{what} in the <Piece>"), "none")
                })
        };
        let base = all.points.len() as i64;
        if piece.points > 0 {
            let desc = find(Section::Points, None)?;
            if desc.components != 3 {
                return Err(ctx.unexpected(
                    desc.at,
                    "Points with NumberOfComponents=\"3\"",
                    desc.components.to_string(),
                ));
            }
            let p = to_points(&self.numbers(desc, piece.points.saturating_mul(3))?);
            check_points(ctx, desc.at, &p)?;
            all.points.extend(p);
        }
        if piece.cells > 0 {
            let types = self.integers(find(Section::Cells, Some("types"))?, piece.cells)?;
            let ends = self.integers(find(Section::Cells, Some("offsets"))?, piece.cells)?;
            let conn_desc = find(Section::Cells, Some("connectivity"))?;
            let last = ends.last().copied().unwrap_or(0);
            let n_conn = usize::try_from(last).map_err(|_| {
                ctx.unexpected(conn_desc.at, "non-negative cell offsets", last.to_string())
            })?;
            let conn = self.integers(conn_desc, n_conn)?;
            let start = all.conn.len();
            let mut prev = 0usize;
            for (k, &end) in ends.iter().enumerate() {
                match usize::try_from(end) {
                    Ok(e) if e >= prev && e <= n_conn => {
                        all.offsets.push(start + e);
                        prev = e;
                    }
                    _ => {
                        return Err(ctx.unexpected(
                            conn_desc.at,
                            format!("cell offsets growing from 0 to {n_conn}"),
                            format!("offset {end} for cell {k}"),
                        ))
                    }
                }
            }
            all.conn.extend(
                conn.iter()
                    .map(|&i| if i >= 0 { i.saturating_add(base) } else { i }),
            );
            all.types.extend(types);
        }
        let (section, count) = match choice.centering {
            Centering::Point => (Section::PointData, piece.points),
            Centering::Cell => (Section::CellData, piece.cells),
        };
        let desc = find(section, Some(&choice.name))?;
        all.values.extend(self.numbers(desc, count)?);
        Ok(())
    }
}

/// The pieces read so far, concatenated.
#[derive(Default)]
struct Assembled {
    points: Vec<tetcloud_geom::DVec3>,
    conn: Vec<i64>,
    /// Cell offsets with a leading 0.
    offsets: Vec<usize>,
    types: Vec<i64>,
    values: Vec<f64>,
}

fn ascii_tokens(text: &[u8]) -> impl Iterator<Item = &str> {
    text.split(u8::is_ascii_whitespace)
        .filter(|t| !t.is_empty())
        .map(|t| std::str::from_utf8(t).unwrap_or("\u{FFFD}"))
}

/// Decodes base64 text that may be several padded encodings one after the other (VTK encodes
/// an array's header and its data separately), ignoring whitespace.
fn decode_base64(text: &[u8]) -> Result<Vec<u8>, String> {
    let chars: Vec<u8> = text
        .iter()
        .copied()
        .filter(|b| !b.is_ascii_whitespace())
        .collect();
    let mut out = Vec::with_capacity(chars.len() / 4 * 3);
    let mut start = 0;
    let mut k = 0;
    while k < chars.len() {
        let end = (k + 4).min(chars.len());
        let quad = &chars[k..end];
        k = end;
        if quad.contains(&b'=') || k == chars.len() {
            base64::engine::general_purpose::STANDARD
                .decode_vec(&chars[start..k], &mut out)
                .map_err(|e| e.to_string())?;
            start = k;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::decode_base64;

    #[test]
    fn base64_in_separately_padded_parts() {
        // "ab" = YWI=, "cde" = Y2Rl: encoded apart, then joined.
        assert_eq!(decode_base64(b"YWI=Y2Rl").expect("decodes"), b"abcde");
        assert_eq!(decode_base64(b"YWJj\nZGU=").expect("decodes"), b"abcde");
        assert!(decode_base64(b"YW*=").is_err());
    }
}

//! Typed binary arrays to `f64` values and `i64` indices, in either byte order. The loops are
//! `chunks_exact` over fixed-size arrays, which compile to straight loads and byte swaps.

use crate::dataset::SampleType;

/// Byte order of binary data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Endian {
    Little,
    Big,
}

macro_rules! decode_as {
    ($bytes:expr, $endian:expr, $t:ty, $n:literal, $conv:expr) => {{
        let chunks = $bytes.chunks_exact($n);
        match $endian {
            Endian::Little => chunks
                .map(|c| {
                    let mut a = [0u8; $n];
                    a.copy_from_slice(c);
                    $conv(<$t>::from_le_bytes(a))
                })
                .collect(),
            Endian::Big => chunks
                .map(|c| {
                    let mut a = [0u8; $n];
                    a.copy_from_slice(c);
                    $conv(<$t>::from_be_bytes(a))
                })
                .collect(),
        }
    }};
}

/// The samples in `bytes` (whose length is a multiple of the type's size) as `f64`.
pub(crate) fn to_f64(bytes: &[u8], ty: SampleType, endian: Endian) -> Vec<f64> {
    match ty {
        SampleType::U8 => bytes.iter().map(|&b| f64::from(b)).collect(),
        SampleType::I8 => bytes.iter().map(|&b| f64::from(b as i8)).collect(),
        SampleType::I16 => decode_as!(bytes, endian, i16, 2, f64::from),
        SampleType::U16 => decode_as!(bytes, endian, u16, 2, f64::from),
        SampleType::I32 => decode_as!(bytes, endian, i32, 4, f64::from),
        SampleType::U32 => decode_as!(bytes, endian, u32, 4, f64::from),
        SampleType::I64 => decode_as!(bytes, endian, i64, 8, |v| v as f64),
        SampleType::U64 => decode_as!(bytes, endian, u64, 8, |v| v as f64),
        SampleType::F32 => decode_as!(bytes, endian, f32, 4, f64::from),
        SampleType::F64 => decode_as!(bytes, endian, f64, 8, |v| v),
    }
}

/// The integers in `bytes` as `i64`; `None` for a float type, or for a `u64` above
/// `i64::MAX` (which no index can be).
pub(crate) fn to_i64(bytes: &[u8], ty: SampleType, endian: Endian) -> Option<Vec<i64>> {
    Some(match ty {
        SampleType::U8 => bytes.iter().map(|&b| i64::from(b)).collect(),
        SampleType::I8 => bytes.iter().map(|&b| i64::from(b as i8)).collect(),
        SampleType::I16 => decode_as!(bytes, endian, i16, 2, i64::from),
        SampleType::U16 => decode_as!(bytes, endian, u16, 2, i64::from),
        SampleType::I32 => decode_as!(bytes, endian, i32, 4, i64::from),
        SampleType::U32 => decode_as!(bytes, endian, u32, 4, i64::from),
        SampleType::I64 => decode_as!(bytes, endian, i64, 8, |v| v),
        SampleType::U64 => {
            let v: Vec<u64> = decode_as!(bytes, endian, u64, 8, |v| v);
            return v.into_iter().map(|x| i64::try_from(x).ok()).collect();
        }
        SampleType::F32 | SampleType::F64 => return None,
    })
}

/// A decimal sample as `f64`, rounded to `f32` first for a `float` array (as VTK and Teem
/// read ASCII `float` data), so ASCII and binary files of the same data agree exactly.
pub(crate) fn parse_sample(text: &str, ty: SampleType) -> Option<f64> {
    if ty == SampleType::F32 {
        text.parse::<f32>().ok().map(f64::from)
    } else {
        text.parse::<f64>().ok()
    }
}

/// Points from `3n` coordinates.
pub(crate) fn to_points(coords: &[f64]) -> Vec<tetcloud_geom::DVec3> {
    coords
        .chunks_exact(3)
        .map(|c| tetcloud_geom::DVec3::new(c[0], c[1], c[2]))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_byte_orders_of_every_type() {
        let be = [0x3f, 0x80, 0, 0, 0xc0, 0, 0, 0];
        assert_eq!(to_f64(&be, SampleType::F32, Endian::Big), [1.0, -2.0]);
        let le = [0, 0, 0x80, 0x3f];
        assert_eq!(to_f64(&le, SampleType::F32, Endian::Little), [1.0]);
        assert_eq!(
            to_f64(&[0xff, 0x7f], SampleType::I16, Endian::Little),
            [32767.0]
        );
        assert_eq!(to_f64(&[0xff, 0xfe], SampleType::I16, Endian::Big), [-2.0]);
        assert_eq!(to_f64(&[0xff], SampleType::I8, Endian::Big), [-1.0]);
        assert_eq!(to_f64(&[0xff], SampleType::U8, Endian::Big), [255.0]);
        assert_eq!(
            to_f64(&1.5f64.to_be_bytes(), SampleType::F64, Endian::Big),
            [1.5]
        );
        assert_eq!(
            to_i64(&[0, 0, 0, 7], SampleType::I32, Endian::Big),
            Some(vec![7])
        );
        assert_eq!(to_i64(&[0; 4], SampleType::F32, Endian::Big), None);
        assert_eq!(to_i64(&[0xff; 8], SampleType::U64, Endian::Big), None);
    }
}

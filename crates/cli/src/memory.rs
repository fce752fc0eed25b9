//! The memory an image needs, estimated before anything is allocated, so that an image too
//! big for the machine is refused with a sentence instead of an allocation abort.
//!
//! The estimate counts the large buffers only: the renderer's frame (`tetcloud_render::Image`
//! keeps a linear colour and a transmittance per pixel, 3 + 3 `f64`), taken `samples²` times
//! (the worst case of supersampling: a frame rendered at `samples`× the resolution), and the
//! encoders' buffers at the final size (PNG: the 8-bit RGB pixels, then the encoded file in a
//! growing `Vec`; EXR: 4 × `f32` per pixel, likewise). The mesh, the order and the tile
//! buffers are not counted: they do not scale with the image.

use anyhow::bail;

/// Bytes per pixel of the renderer's frame: colour and transmittance, 3 `f64` each.
pub const FRAME_BYTES_PER_PIXEL: u64 = 48;
/// Bytes per pixel while the PNG is encoded: 3 bytes of sRGB pixels plus up to 3 bytes of
/// encoded file, kept in a `Vec` that may have doubled its capacity.
pub const PNG_BYTES_PER_PIXEL: u64 = 3 + 2 * 3;
/// Bytes per pixel while the EXR is encoded: 16 bytes of `f32` RGBA in a `Vec` that may have
/// doubled its capacity.
pub const EXR_BYTES_PER_PIXEL: u64 = 2 * 16;

/// The estimated peak bytes of a `width × height` image rendered with `samples²` samples per
/// pixel and encoded as PNG and/or EXR (module docs).
#[must_use]
pub fn image_bytes(width: u32, height: u32, samples: u32, png: bool, exr: bool) -> u128 {
    let pixels = u128::from(width) * u128::from(height);
    let s2 = u128::from(samples) * u128::from(samples);
    let outputs =
        if png { PNG_BYTES_PER_PIXEL } else { 0 } + if exr { EXR_BYTES_PER_PIXEL } else { 0 };
    pixels * (u128::from(FRAME_BYTES_PER_PIXEL) * s2 + u128::from(outputs))
}

/// `MemAvailable` from the text of `/proc/meminfo`, in bytes.
#[must_use]
pub fn parse_mem_available(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let mut words = line["MemAvailable:".len()..].split_whitespace();
    let kib: u64 = words.next()?.parse().ok()?;
    match words.next() {
        Some("kB") | None => kib.checked_mul(1024),
        Some(_) => None,
    }
}

/// The memory available to a new allocation, from `/proc/meminfo` (Linux); `None` where it
/// cannot be read.
#[must_use]
pub fn available_bytes() -> Option<u64> {
    parse_mem_available(&std::fs::read_to_string("/proc/meminfo").ok()?)
}

fn gib(bytes: u128) -> f64 {
    bytes as f64 / f64::from(1u32 << 30)
}

/// Peak bytes per point of `tetcloud render` on scattered points, apart from the image: the
/// file's bytes, the cloud, the Delaunay tetrahedralization (about 6.75 cells of 32 bytes per
/// point), the power sort's per-cell keys and the values. Measured: 1230 bytes per point on
/// 300k random points (maximum resident set, 16² image); rounded up.
pub const RENDER_BYTES_PER_POINT: u64 = 1300;

/// Peak bytes per point of `tetcloud render` on a lattice, apart from the image: the boxes'
/// corner ids, the points, values and (for contours) gradients. Measured: 190 bytes per point
/// on the 68³ HiPIP lattice (maximum resident set, 16² image); rounded up.
pub const LATTICE_BYTES_PER_POINT: u64 = 256;

/// Parses a memory size: bytes, or a number with `K`, `M`, `G` or `T` (powers of 1024,
/// optionally followed by `B` or `iB`), e.g. `512M`, `8G`, `1.5GiB`.
///
/// # Errors
/// A sentence naming the text when it is not such a size.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let digits = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(digits);
    let scale: u64 = match unit.trim().to_ascii_uppercase().as_str() {
        "" | "B" => 1,
        "K" | "KB" | "KIB" => 1 << 10,
        "M" | "MB" | "MIB" => 1 << 20,
        "G" | "GB" | "GIB" => 1 << 30,
        "T" | "TB" | "TIB" => 1 << 40,
        _ => {
            return Err(format!(
                "expected a memory size such as 512M or 8G, found {text:?}"
            ))
        }
    };
    match number.parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v * (scale as f64) < u64::MAX as f64 => {
            Ok((v * scale as f64) as u64)
        }
        _ => Err(format!(
            "expected a positive memory size such as 512M or 8G, found {text:?}"
        )),
    }
}

/// A size for people: MiB below a GiB, else GiB with one decimal.
fn size_text(bytes: u128) -> String {
    if bytes < 1 << 30 {
        format!("{:.0} MiB", bytes as f64 / f64::from(1u32 << 20))
    } else {
        format!("{:.1} GiB", gib(bytes))
    }
}

/// Refuses `points` points whose estimated peak (`per_point` bytes each:
/// [`RENDER_BYTES_PER_POINT`] or [`LATTICE_BYTES_PER_POINT`]; plus `image` bytes) exceeds
/// `limit`, before any of it is allocated.
///
/// # Errors
/// A sentence with the estimate, the limit and where the limit came from.
pub fn check_points_memory(
    points: usize,
    per_point: u64,
    image: u128,
    limit: Option<(u64, &str)>,
) -> anyhow::Result<()> {
    let need = points as u128 * u128::from(per_point) + image;
    if let Some((limit, source)) = limit {
        if need > u128::from(limit) {
            bail!(
                "{points} points need about {} to make into cells, order and render ({per_point} bytes per point plus {} for the image), more than the {} of {source}; use fewer points or a smaller image, or raise --max-memory",
                size_text(need),
                size_text(image),
                size_text(u128::from(limit))
            );
        }
    }
    Ok(())
}

/// Refuses an image whose estimated memory ([`image_bytes`]) exceeds `available` (when
/// known) or what a single allocation can address.
///
/// # Errors
/// A sentence with the image size, the estimate and the memory available.
pub fn check_image_memory(
    width: u32,
    height: u32,
    samples: u32,
    (png, exr): (bool, bool),
    available: Option<u64>,
) -> anyhow::Result<()> {
    let need = image_bytes(width, height, samples, png, exr);
    let what = if samples > 1 {
        format!("a {width}x{height} image with {samples}x{samples} samples per pixel")
    } else {
        format!("a {width}x{height} image")
    };
    if need > isize::MAX as u128 {
        bail!(
            "{what} needs about {:.1} GiB, more than this machine can address; make it smaller",
            gib(need)
        );
    }
    if let Some(avail) = available {
        if need > u128::from(avail) {
            bail!(
                "{what} needs about {} of memory, but only {} is available; make it smaller (camera.width, camera.height{})",
                size_text(need),
                size_text(u128::from(avail)),
                if samples > 1 { ", samples" } else { "" }
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_with_units_and_bad_ones_are_named() {
        assert_eq!(parse_size("1024"), Ok(1024));
        assert_eq!(parse_size("512M"), Ok(512 << 20));
        assert_eq!(parse_size("8G"), Ok(8 << 30));
        assert_eq!(parse_size("1.5GiB"), Ok(3 << 29));
        assert_eq!(parse_size(" 2 kb"), Ok(2048));
        for bad in ["", "G", "-1G", "0", "12Q", "nanG", "1e400"] {
            let e = parse_size(bad).unwrap_err();
            assert!(e.contains(&format!("{bad:?}")), "{e}");
        }
    }

    #[test]
    fn points_over_the_limit_are_refused_with_the_estimate() {
        assert!(
            check_points_memory(1000, RENDER_BYTES_PER_POINT, 0, Some((2_000_000, "x"))).is_ok()
        );
        assert!(check_points_memory(1000, RENDER_BYTES_PER_POINT, 0, None).is_ok());
        let e = check_points_memory(
            1_000_000,
            RENDER_BYTES_PER_POINT,
            1 << 30,
            Some((1 << 30, "--max-memory")),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("1000000 points need about 2.2 GiB"), "{e}");
        assert!(e.contains("1.0 GiB of --max-memory"), "{e}");
    }

    #[test]
    fn estimate_counts_frame_samples_and_encoders() {
        assert_eq!(image_bytes(10, 20, 1, false, false), 200 * 48);
        assert_eq!(image_bytes(10, 20, 3, false, false), 200 * 48 * 9);
        assert_eq!(image_bytes(10, 20, 1, true, true), 200 * (48 + 9 + 32));
        // 40000² at 48 B/pixel: the 77 GB of the review finding, and more with the encoders.
        assert!(image_bytes(40_000, 40_000, 1, true, false) > 76_800_000_000);
        assert_eq!(
            image_bytes(u32::MAX, u32::MAX, 16, true, true),
            u128::from(u32::MAX).pow(2) * (48 * 256 + 41)
        );
    }

    #[test]
    fn meminfo_is_parsed() {
        let text =
            "MemTotal:       24000000 kB\nMemFree:         1000 kB\nMemAvailable:   23000000 kB\n";
        assert_eq!(parse_mem_available(text), Some(23_000_000 * 1024));
        assert_eq!(parse_mem_available("MemTotal: 5 kB\n"), None);
        assert_eq!(parse_mem_available("MemAvailable: lots\n"), None);
    }

    #[test]
    fn too_big_is_refused_with_the_numbers() {
        let e = check_image_memory(40_000, 40_000, 1, (true, false), Some(24 << 30))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("a 40000x40000 image needs about") && e.contains("24.0 GiB is available"),
            "{e}"
        );
        assert!(check_image_memory(512, 512, 1, (true, true), Some(1 << 30)).is_ok());
        // 16x16 samples multiply the frame by 256.
        assert!(check_image_memory(2000, 2000, 16, (true, false), Some(24 << 30)).is_err());
        // Unknown available memory: only the address-space limit applies.
        assert!(check_image_memory(40_000, 40_000, 1, (true, false), None).is_ok());
        assert!(check_image_memory(65_536, 65_536, 16, (true, true), None).is_ok());
    }
}

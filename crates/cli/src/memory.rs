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
                "{what} needs about {:.1} GiB of memory, but only {:.1} GiB is available; make it smaller (camera.width, camera.height{})",
                gib(need),
                gib(u128::from(avail)),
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

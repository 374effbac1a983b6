//! PNG images to and from flat values in 0..1.

use image::{DynamicImage, ImageFormat};
use morphspace_core::{Object, Shape};

/// Decodes a PNG: grey to 1 channel, grey+alpha and RGBA to 4, RGB to 3,
/// scaled to 0..1 through 16 bits so that 8- and 16-bit files are exact.
pub fn decode(bytes: &[u8]) -> Result<Object, String> {
    let img = image::load_from_memory_with_format(bytes, ImageFormat::Png)
        .map_err(|e| format!("not a PNG image: {e}"))?;
    let (w, h) = (img.width() as usize, img.height() as usize);
    let color = img.color();
    let (channels, raw): (usize, Vec<u16>) = if color.has_alpha() {
        (4, img.to_rgba16().into_raw())
    } else if color.has_color() {
        (3, img.to_rgb16().into_raw())
    } else {
        (1, img.to_luma16().into_raw())
    };
    let pixels = raw.into_iter().map(|x| x as f64 / 65535.0).collect();
    Object::image(w, h, channels, pixels).map_err(|e| e.to_string())
}

/// The values a PNG decodes to (width x height x channels, as [`decode`]
/// makes them), read from its IHDR chunk alone: a 166 KB file can declare
/// 16000 x 16000 pixels, and this is what is checked against the bounds
/// before a byte of pixels is allocated.
pub fn header_values(bytes: &[u8]) -> Result<usize, String> {
    const SIGNATURE: &[u8] = b"\x89PNG\r\n\x1a\n";
    if bytes.len() < 26 || &bytes[..8] != SIGNATURE || &bytes[12..16] != b"IHDR" {
        return Err("not a PNG image: no PNG signature and IHDR chunk".into());
    }
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().expect("4 bytes")) as usize;
    let (w, h) = (be(16), be(20));
    // Colour type: 0 grey, 2 RGB, 3 palette (RGB, or RGBA with tRNS), 4 grey
    // and alpha, 6 RGBA; decode() keeps grey as 1 channel, alpha as 4.
    let channels = match bytes[25] {
        0 => 1,
        2 => 3,
        3 | 4 | 6 => 4,
        c => return Err(format!("not a PNG image: colour type {c}")),
    };
    Ok(w.saturating_mul(h).saturating_mul(channels))
}

/// Width, height and channels of an image shape, and its pixel value count
/// (a PNG holds the pixels; landmarks, which follow them, are not drawn).
fn dims(shape: &Shape) -> Result<(u32, u32, usize, usize), String> {
    match shape.pixels() {
        Some(((width, height, channels), pixels)) => {
            Ok((width as u32, height as u32, channels, pixels))
        }
        None => Err("only image spaces have a PNG form".into()),
    }
}

/// 8-bit samples, clamping to 0..1 (extrapolated images may leave that
/// range), rounded half to even as numpy's `round` and `rint` do, so that
/// a client's `(x * 255).round()` gives the same bytes.
fn to_bytes(values: &[f64]) -> Vec<u8> {
    values
        .iter()
        .map(|x| (x.clamp(0.0, 1.0) * 255.0).round_ties_even() as u8)
        .collect()
}

/// Encodes flat values of an image shape as an 8-bit PNG.
pub fn encode(shape: &Shape, values: &[f64]) -> Result<Vec<u8>, String> {
    let (w, h, channels, pixels) = dims(shape)?;
    let bytes = to_bytes(&values[..pixels]);
    let img = match channels {
        1 => image::GrayImage::from_raw(w, h, bytes).map(DynamicImage::ImageLuma8),
        3 => image::RgbImage::from_raw(w, h, bytes).map(DynamicImage::ImageRgb8),
        _ => image::RgbaImage::from_raw(w, h, bytes).map(DynamicImage::ImageRgba8),
    }
    .ok_or("pixel count does not match the image size")?;
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(out.into_inner())
}

/// An animated PNG (APNG) of image frames shown at `times` (seconds), looping.
/// Each frame's delay is the gap to the next (the last repeats the previous
/// gap), in milliseconds.
pub fn encode_animation(
    shape: &Shape,
    frames: &[Vec<f64>],
    times: &[f64],
) -> Result<Vec<u8>, String> {
    let (w, h, channels, pixels) = dims(shape)?;
    let mut out = Vec::new();
    {
        let mut enc = ::png::Encoder::new(&mut out, w, h);
        enc.set_color(match channels {
            1 => ::png::ColorType::Grayscale,
            3 => ::png::ColorType::Rgb,
            _ => ::png::ColorType::Rgba,
        });
        enc.set_depth(::png::BitDepth::Eight);
        enc.set_animated(frames.len() as u32, 0)
            .map_err(|e| e.to_string())?;
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        for (k, f) in frames.iter().enumerate() {
            let gap = match (times.get(k), times.get(k + 1)) {
                (Some(a), Some(b)) => b - a,
                _ if k > 0 => times[k] - times[k - 1],
                _ => 0.1,
            };
            let ms = (gap * 1000.0).round().clamp(1.0, 65535.0) as u16;
            writer
                .set_frame_delay(ms, 1000)
                .map_err(|e| e.to_string())?;
            writer
                .write_image_data(&to_bytes(&f[..pixels]))
                .map_err(|e| e.to_string())?;
        }
        writer.finish().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::to_bytes;

    #[test]
    fn samples_round_half_to_even_and_clamp() {
        // k + 0.5 levels, exactly representable: 0.5/255 and 2.5/255 and so on.
        let half = |k: f64| (k + 0.5) / 255.0;
        let got = to_bytes(&[half(0.0), half(1.0), half(2.0), half(253.0), -0.3, 1.7, 0.5]);
        assert_eq!(got, [0, 2, 2, 254, 0, 255, 128]);
    }
}

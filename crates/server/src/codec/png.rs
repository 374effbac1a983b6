//! PNG images to and from flat values in 0..1, through the `png` crate
//! (the decoder and encoder the `image` crate wraps; its colour
//! conversions, management and other formats are not needed here, and
//! were a sixth of a cold build).

use morphspace_core::{Object, Shape};

/// Bytes a decode may allocate for its pixels: the `image` crate's
/// default, which this service decoded with before (the bounds on values
/// are checked before, from the header: [`header_values`]).
const DECODE_BYTES_MOST: usize = 512 * 1024 * 1024;

/// Decodes a PNG: grey to 1 channel, grey+alpha and RGBA to 4, RGB (and a
/// palette without transparency) to 3, scaled to 0..1 through 16 bits so
/// that 8- and 16-bit files are exact. Bit depths below 8 are expanded to
/// 8 and palettes to their colours (the decoder's `EXPAND`).
pub fn decode(bytes: &[u8]) -> Result<Object, String> {
    let bad = |e: ::png::DecodingError| format!("not a PNG image: {e}");
    let mut decoder = ::png::Decoder::new_with_limits(
        std::io::Cursor::new(bytes),
        ::png::Limits {
            bytes: DECODE_BYTES_MOST,
        },
    );
    decoder.set_transformations(::png::Transformations::EXPAND);
    let mut reader = decoder.read_info().map_err(bad)?;
    let size = reader
        .output_buffer_size()
        .ok_or("not a PNG image: its size overflows")?;
    let mut buf = vec![0u8; size];
    let frame = reader.next_frame(&mut buf).map_err(bad)?;
    buf.truncate(frame.buffer_size());
    let (w, h) = (frame.width as usize, frame.height as usize);
    // Samples as 16-bit levels: an 8-bit one x is x * 257, exactly.
    let levels: Vec<u16> = match frame.bit_depth {
        ::png::BitDepth::Sixteen => buf
            .chunks_exact(2)
            .map(|b| u16::from_be_bytes([b[0], b[1]]))
            .collect(),
        ::png::BitDepth::Eight => buf.iter().map(|&x| u16::from(x) * 257).collect(),
        d => return Err(format!("not a PNG image: bit depth {d:?} after expansion")),
    };
    use ::png::ColorType::*;
    let (channels, raw): (usize, Vec<u16>) = match frame.color_type {
        Grayscale => (1, levels),
        Rgb => (3, levels),
        Rgba => (4, levels),
        // Grey and alpha as RGBA: the grey in each colour channel.
        GrayscaleAlpha => (
            4,
            levels
                .chunks_exact(2)
                .flat_map(|ga| [ga[0], ga[0], ga[0], ga[1]])
                .collect(),
        ),
        Indexed => return Err("not a PNG image: its palette did not expand".into()),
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

/// Encodes flat values of an image shape as an 8-bit PNG, with the fast
/// compression and adaptive filters (the `image` crate's defaults, which
/// encoded for this service before: the same bytes).
pub fn encode(shape: &Shape, values: &[f64]) -> Result<Vec<u8>, String> {
    let (w, h, channels, pixels) = dims(shape)?;
    let bytes = to_bytes(&values[..pixels]);
    let mut out = Vec::new();
    {
        let mut enc = ::png::Encoder::new(&mut out, w, h);
        enc.set_color(color(channels));
        enc.set_depth(::png::BitDepth::Eight);
        enc.set_compression(::png::Compression::Fast);
        enc.set_filter(::png::Filter::Adaptive);
        let mut writer = enc.write_header().map_err(|e| e.to_string())?;
        writer.write_image_data(&bytes).map_err(|e| e.to_string())?;
        writer.finish().map_err(|e| e.to_string())?;
    }
    Ok(out)
}

/// The PNG colour type of `channels` values per pixel.
fn color(channels: usize) -> ::png::ColorType {
    match channels {
        1 => ::png::ColorType::Grayscale,
        3 => ::png::ColorType::Rgb,
        _ => ::png::ColorType::Rgba,
    }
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
        enc.set_color(color(channels));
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

    /// A PNG of `w` x 2 pixels of `color` at `depth`, written by the `png`
    /// crate from `data` (and a palette and transparency, if given).
    fn file(
        w: u32,
        color: png::ColorType,
        depth: png::BitDepth,
        data: &[u8],
        palette: Option<(&[u8], &[u8])>,
    ) -> Vec<u8> {
        let mut out = Vec::new();
        let mut enc = png::Encoder::new(&mut out, w, 2);
        enc.set_color(color);
        enc.set_depth(depth);
        if let Some((rgb, alpha)) = palette {
            enc.set_palette(rgb.to_vec());
            enc.set_trns(alpha.to_vec());
        }
        let mut writer = enc.write_header().unwrap();
        writer.write_image_data(data).unwrap();
        writer.finish().unwrap();
        out
    }

    /// 16-bit levels as `decode` gives them.
    fn of16(levels: &[u16]) -> Vec<f64> {
        levels.iter().map(|&x| x as f64 / 65535.0).collect()
    }

    /// 8-bit samples as `decode` gives them: through 16 bits (x * 257).
    fn of8(samples: &[u8]) -> Vec<f64> {
        of16(
            &samples
                .iter()
                .map(|&x| u16::from(x) * 257)
                .collect::<Vec<_>>(),
        )
    }

    #[test]
    fn decodes_every_colour_type_and_depth_to_its_levels() {
        use png::{BitDepth::*, ColorType::*};
        let ramp = |n: usize| -> Vec<u8> { (0..n).map(|k| (k * 37 % 256) as u8).collect() };
        let be16 = |b: &[u8]| -> Vec<u16> {
            b.chunks(2)
                .map(|p| u16::from_be_bytes([p[0], p[1]]))
                .collect()
        };
        // Grey and alpha: the grey in each colour channel, then the alpha.
        let grey_alpha = |levels: Vec<u16>| -> Vec<u16> {
            levels
                .chunks(2)
                .flat_map(|p| [p[0], p[0], p[0], p[1]])
                .collect()
        };
        let widen =
            |b: Vec<u8>| -> Vec<u16> { b.into_iter().map(|x| u16::from(x) * 257).collect() };
        let palette = ramp(9);
        let index = [0u8, 1, 2, 2, 1, 0];
        let colours = |alpha: Option<[u8; 3]>| -> Vec<u8> {
            index
                .iter()
                .flat_map(|&i| {
                    let i = i as usize;
                    let rgb = palette[3 * i..3 * i + 3].to_vec();
                    match alpha {
                        Some(a) => [rgb, vec![a[i]]].concat(),
                        None => rgb,
                    }
                })
                .collect()
        };
        // (file, channels, the values decode must give)
        let cases: Vec<(Vec<u8>, usize, Vec<f64>)> = vec![
            (file(3, Grayscale, Eight, &ramp(6), None), 1, of8(&ramp(6))),
            (
                file(3, Grayscale, Sixteen, &ramp(12), None),
                1,
                of16(&be16(&ramp(12))),
            ),
            (
                file(8, Grayscale, One, &[0b1011_0010, 0b0100_1101], None),
                1,
                of8(&[1, 0, 1, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 1].map(|b| b * 255)),
            ),
            (
                file(4, Grayscale, Four, &[0x1f, 0xa5, 0x3c, 0x70], None),
                1,
                of8(&[0x1, 0xf, 0xa, 0x5, 0x3, 0xc, 0x7, 0x0].map(|v| v * 17)),
            ),
            (
                file(3, GrayscaleAlpha, Eight, &ramp(12), None),
                4,
                of16(&grey_alpha(widen(ramp(12)))),
            ),
            (
                file(3, GrayscaleAlpha, Sixteen, &ramp(24), None),
                4,
                of16(&grey_alpha(be16(&ramp(24)))),
            ),
            (file(3, Rgb, Eight, &ramp(18), None), 3, of8(&ramp(18))),
            (
                file(3, Rgb, Sixteen, &ramp(36), None),
                3,
                of16(&be16(&ramp(36))),
            ),
            (file(3, Rgba, Eight, &ramp(24), None), 4, of8(&ramp(24))),
            (
                file(3, Rgba, Sixteen, &ramp(48), None),
                4,
                of16(&be16(&ramp(48))),
            ),
            (
                file(3, Indexed, Eight, &index, Some((&palette, &[255, 128, 0]))),
                4,
                of8(&colours(Some([255, 128, 0]))),
            ),
            (
                file(3, Indexed, Eight, &index, Some((&palette, &[]))),
                3,
                of8(&colours(None)),
            ),
        ];
        for (k, (bytes, channels, want)) in cases.iter().enumerate() {
            let ours = super::decode(bytes).unwrap();
            let ((w, h, c), pixels) = ours.shape().pixels().unwrap();
            assert_eq!((c, h, w * h * c), (*channels, 2, want.len()), "case {k}");
            assert_eq!(&ours.values()[..pixels], &want[..], "case {k}");
        }
    }

    #[test]
    fn encodes_what_decodes_to_its_8_bit_levels() {
        for channels in [1usize, 3, 4] {
            let (w, h) = (5usize, 3usize);
            let values: Vec<f64> = (0..w * h * channels)
                .map(|k| (k as f64 * 0.173) % 1.0)
                .collect();
            let object = morphspace_core::Object::image(w, h, channels, values.clone()).unwrap();
            let file = super::encode(object.shape(), &values).unwrap();
            let back = super::decode(&file).unwrap();
            assert_eq!(
                back.values(),
                &of8(&to_bytes(&values))[..],
                "{channels} channels"
            );
        }
    }

    #[test]
    fn samples_round_half_to_even_and_clamp() {
        // k + 0.5 levels, exactly representable: 0.5/255 and 2.5/255 and so on.
        let half = |k: f64| (k + 0.5) / 255.0;
        let got = to_bytes(&[half(0.0), half(1.0), half(2.0), half(253.0), -0.3, 1.7, 0.5]);
        assert_eq!(got, [0, 2, 2, 254, 0, 255, 128]);
    }
}

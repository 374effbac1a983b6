//! PNG files for the tests, written and read with the `png` crate (the
//! decoder and encoder every Rust PNG library wraps), so that inputs are
//! built and answers checked by code the service's own codec does not
//! share beyond that crate.

/// A PNG of `w` x `h` pixels of `color` at `depth` from `data` (samples
/// in the file's order; 16-bit ones big-endian).
pub fn png_file(
    w: u32,
    h: u32,
    color: png::ColorType,
    depth: png::BitDepth,
    data: &[u8],
) -> Vec<u8> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(color);
        enc.set_depth(depth);
        let mut writer = enc.write_header().unwrap();
        writer.write_image_data(data).unwrap();
        writer.finish().unwrap();
    }
    out
}

/// An 8-bit RGB PNG of `w` x `h` pixels from `rgb(x, y)`.
pub fn rgb_png(w: u32, h: u32, rgb: impl Fn(u32, u32) -> [u8; 3]) -> Vec<u8> {
    let data: Vec<u8> = (0..h)
        .flat_map(|y| (0..w).map(move |x| (x, y)))
        .flat_map(|(x, y)| rgb(x, y))
        .collect();
    png_file(w, h, png::ColorType::Rgb, png::BitDepth::Eight, &data)
}

/// A PNG's width, height, colour type and 8-bit samples in file order.
pub fn png_pixels(bytes: &[u8]) -> (u32, u32, png::ColorType, Vec<u8>) {
    let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    decoder.set_transformations(png::Transformations::EXPAND);
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let frame = reader.next_frame(&mut buf).unwrap();
    assert_eq!(frame.bit_depth, png::BitDepth::Eight, "an 8-bit PNG");
    buf.truncate(frame.buffer_size());
    (frame.width, frame.height, frame.color_type, buf)
}

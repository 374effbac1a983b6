//! Polygons as SVG, still or animated.

/// The view box `x y w h` around all points of all frames, with a margin,
/// and the stroke width that suits it.
fn frame_box<'a>(frames: impl Iterator<Item = &'a [f64]>) -> ([f64; 4], f64) {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in frames.flat_map(|v| v.chunks(2)) {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let size = (x1 - x0).max(y1 - y0).max(1e-12);
    let pad = 0.05 * size;
    (
        [x0 - pad, y0 - pad, x1 - x0 + 2.0 * pad, y1 - y0 + 2.0 * pad],
        size * 0.01,
    )
}

fn points(values: &[f64]) -> String {
    values
        .chunks(2)
        .map(|p| format!("{},{}", p[0], p[1]))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The document around one polygon element (y up, as in the coordinates, by
/// flipping the drawing).
fn document(view: [f64; 4], stroke: f64, first: &[f64], inner: &str) -> String {
    let [x, y, w, h] = view;
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{x} {y} {w} {h}\">\
<g transform=\"translate(0 {}) scale(1 -1)\">\
<polygon points=\"{}\" fill=\"#9ecae1\" stroke=\"#08519c\" stroke-width=\"{stroke}\">{inner}</polygon></g></svg>\n",
        2.0 * y + h,
        points(first),
    )
}

/// An SVG document drawing the closed polygon, with a view box fitted to it.
pub fn polygon(values: &[f64]) -> String {
    let (view, stroke) = frame_box(std::iter::once(values));
    document(view, stroke, values, "")
}

/// An SVG animation (SMIL `<animate>` of the points) through `frames` at
/// `times` (seconds from the first), looping; the view box holds every frame.
pub fn polygon_animation(frames: &[Vec<f64>], times: &[f64]) -> String {
    let (view, stroke) = frame_box(frames.iter().map(Vec::as_slice));
    let (t0, t1) = (times[0], *times.last().expect("a frame"));
    let dur = (t1 - t0).max(1e-3);
    let key_times: Vec<String> = times
        .iter()
        .map(|t| format!("{}", ((t - t0) / dur).clamp(0.0, 1.0)))
        .collect();
    let values: Vec<String> = frames.iter().map(|f| points(f)).collect();
    let inner = if frames.len() < 2 {
        String::new()
    } else {
        format!(
            "<animate attributeName=\"points\" dur=\"{dur}s\" repeatCount=\"indefinite\" calcMode=\"linear\" keyTimes=\"{}\" values=\"{}\"/>",
            key_times.join(";"),
            values.join(";")
        )
    };
    document(view, stroke, &frames[0], &inner)
}

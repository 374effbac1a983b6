//! Polygons as SVG.

/// An SVG document drawing the closed polygon, with a view box fitted to it
/// (y up, as in the coordinates, by flipping the drawing).
pub fn polygon(values: &[f64]) -> String {
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in values.chunks(2) {
        x0 = x0.min(p[0]);
        x1 = x1.max(p[0]);
        y0 = y0.min(p[1]);
        y1 = y1.max(p[1]);
    }
    let size = (x1 - x0).max(y1 - y0).max(1e-12);
    let pad = 0.05 * size;
    let points: Vec<String> = values
        .chunks(2)
        .map(|p| format!("{},{}", p[0], p[1]))
        .collect();
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"{} {} {} {}\">\
<g transform=\"translate(0 {}) scale(1 -1)\">\
<polygon points=\"{}\" fill=\"#9ecae1\" stroke=\"#08519c\" stroke-width=\"{}\"/></g></svg>\n",
        x0 - pad,
        y0 - pad,
        x1 - x0 + 2.0 * pad,
        y1 - y0 + 2.0 * pad,
        y0 + y1,
        points.join(" "),
        size * 0.01
    )
}

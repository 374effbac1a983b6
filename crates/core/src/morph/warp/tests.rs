use super::*;
use crate::morph::prepare;
use crate::object::Object;

/// A grey `w` x `h` image of `f` at pixel centres, with landmarks.
fn image(w: usize, h: usize, f: impl Fn(f64, f64) -> f64, marks: &[[f64; 2]]) -> Object {
    let mut px = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            px.push(f(x as f64 + 0.5, y as f64 + 0.5));
        }
    }
    Object::image_with_landmarks(w, h, 1, px, marks).unwrap()
}

fn ring(c: [f64; 2], r: f64, n: usize) -> Vec<[f64; 2]> {
    let mut v = vec![c];
    v.extend((0..n).map(|i| {
        let a = std::f64::consts::TAU * i as f64 / n as f64;
        [c[0] + r * a.cos(), c[1] + r * a.sin()]
    }));
    v
}

fn disc(c: [f64; 2], r: f64) -> impl Fn(f64, f64) -> f64 {
    move |x, y| {
        if (x - c[0]).hypot(y - c[1]) <= r {
            0.0
        } else {
            1.0
        }
    }
}

fn both() -> [Arc<dyn Morph>; 2] {
    [Arc::new(Warp::affine()), Arc::new(Warp::thin_plate())]
}

#[test]
fn the_ends_are_the_bases_bit_for_bit() {
    let a = image(
        23,
        17,
        |x, y| (x * 0.3).sin() * (y * 0.2).cos(),
        &ring([11.0, 8.0], 5.0, 6),
    );
    let b = image(
        23,
        17,
        |x, y| 0.5 + 0.1 * x - 0.05 * y,
        &ring([12.5, 9.0], 6.0, 6),
    );
    for m in both() {
        let m = prepare(m, a.shape(), a.values()).unwrap();
        let at = |t| m.morph(a.shape(), a.values(), b.values(), t).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&at(0.0)), bits(a.values()), "{}", m.name());
        assert_eq!(bits(&at(1.0)), bits(b.values()), "{}", m.name());
        // In between, the landmarks are interpolated exactly as stated.
        let mid = at(0.25);
        let p = 23 * 17;
        for (j, (la, lb)) in a.landmarks().iter().zip(b.landmarks()).enumerate() {
            for k in 0..2 {
                assert_eq!(mid[p + 2 * j + k], 0.75 * la[k] + 0.25 * lb[k]);
            }
        }
    }
}

#[test]
fn an_affine_motion_of_the_landmarks_reproduces_the_affinely_warped_image() {
    // B is A's smooth image moved by T (turned 8 degrees and scaled 1.05
    // about the centre, then shifted), with A's landmarks moved by T.
    let f = |x: f64, y: f64| 0.5 + 0.4 * (x / 5.0).sin() * (y / 7.0).cos();
    let (cx, cy, th, sc, sh) = (32.0, 32.0, 8f64.to_radians(), 1.05, [1.5, -1.0]);
    let t = |p: [f64; 2]| {
        let (dx, dy) = (p[0] - cx, p[1] - cy);
        [
            cx + sc * (th.cos() * dx - th.sin() * dy) + sh[0],
            cy + sc * (th.sin() * dx + th.cos() * dy) + sh[1],
        ]
    };
    let t_inv = |p: [f64; 2]| {
        let (dx, dy) = ((p[0] - cx - sh[0]) / sc, (p[1] - cy - sh[1]) / sc);
        [
            cx + th.cos() * dx + th.sin() * dy,
            cy - th.sin() * dx + th.cos() * dy,
        ]
    };
    let marks = ring([cx, cy], 20.0, 10);
    let a = image(64, 64, f, &marks);
    let moved: Vec<[f64; 2]> = marks.iter().map(|&p| t(p)).collect();
    let b = image(
        64,
        64,
        |x, y| {
            let q = t_inv([x, y]);
            f(q[0], q[1])
        },
        &moved,
    );
    let m = Warp::prepared(WarpField::Affine, a.shape(), a.values()).unwrap();
    let warped = m.warp_to(a.shape(), a.values(), &moved).unwrap();
    // Inside the ring every triangle is one of landmarks only, whose
    // affine map is T itself: only bilinear sampling error remains.
    let (mut worst, mut unwarped) = (0.0f64, 0.0f64);
    for y in 0..64 {
        for x in 0..64 {
            let (xc, yc) = (x as f64 + 0.5, y as f64 + 0.5);
            if (xc - cx - sh[0]).hypot(yc - cy - sh[1]) < 17.0 {
                let i = y * 64 + x;
                worst = worst.max((warped[i] - b.values()[i]).abs());
                unwarped = unwarped.max((a.values()[i] - b.values()[i]).abs());
            }
        }
    }
    assert!(worst < 4e-3, "warped differs by {worst}");
    assert!(
        unwarped > 0.1,
        "the test needs a visible motion, {unwarped}"
    );
}

#[test]
fn a_moving_disc_is_one_disc_halfway_not_two_half_discs() {
    let (ca, ra, cb, rb) = ([20.0, 32.0], 8.0, [44.0, 30.0], 12.0);
    let a = image(64, 64, disc(ca, ra), &ring(ca, ra, 16));
    let b = image(64, 64, disc(cb, rb), &ring(cb, rb, 16));
    for m in both() {
        let m = prepare(m, a.shape(), a.values()).unwrap();
        let mid = m.morph(a.shape(), a.values(), b.values(), 0.5).unwrap();
        let (mut n, mut sx, mut sy) = (0.0, 0.0, 0.0);
        for y in 0..64 {
            for x in 0..64 {
                if mid[y * 64 + x] < 0.5 {
                    n += 1.0;
                    sx += x as f64 + 0.5;
                    sy += y as f64 + 0.5;
                }
            }
        }
        let want = std::f64::consts::PI * 10.0 * 10.0;
        assert!(
            (n - want).abs() < 0.05 * want,
            "{}: area {n} vs {want}",
            m.name()
        );
        let (x, y) = (sx / n, sy / n);
        assert!(
            (x - 32.0).abs() < 0.5 && (y - 31.0).abs() < 0.5,
            "{}: centroid ({x}, {y})",
            m.name()
        );
        // The linear morph of the same pair has no pixel darker than 0.5.
        let lin = crate::morph::Linear
            .morph(a.shape(), a.values(), b.values(), 0.5)
            .unwrap();
        assert!(lin[..64 * 64].iter().all(|&v| v >= 0.5));
    }
}

#[test]
fn extrapolation_moves_the_landmarks_past_the_ends_with_the_nearer_texture() {
    let (ca, cb) = ([24.0, 32.0], [32.0, 32.0]);
    let a = image(64, 64, disc(ca, 6.0), &ring(ca, 6.0, 8));
    let b = image(64, 64, disc(cb, 6.0), &ring(cb, 6.0, 8));
    let m = prepare(Arc::new(Warp::affine()), a.shape(), a.values()).unwrap();
    let far = m.morph(a.shape(), a.values(), b.values(), 1.5).unwrap();
    let p = 64 * 64;
    assert!(
        (far[p] - 36.0).abs() < 1e-12,
        "the centre landmark at {}",
        far[p]
    );
    // The texture is B's warped: values stay in B's range.
    assert!(far[..p].iter().all(|&v| (0.0..=1.0).contains(&v)));
    assert!(far[32 * 64 + 36] < 0.5 && far[32 * 64 + 28] > 0.5);
}

#[test]
fn the_thin_plate_grid_is_close_to_the_exact_spline() {
    // A disc's ring moved far and grown, with points 4.7 px apart (step
    // 1) and 17.7 px apart (step 2), on 64 and 160 px images.
    for (side, ra, rb, step) in [(64usize, 8.0, 12.0, 1), (160, 30.0, 45.0, 2)] {
        let c = side as f64 / 2.0;
        let (ca, cb) = ([c - 0.2 * c, c], [c + 0.25 * c, c - 2.0]);
        let mut from = ring(ca, ra, 16);
        let mut to = ring(cb, rb, 16);
        let border = controls(side, side, 0, &[]);
        from.extend(&border);
        to.extend(&border);
        assert_eq!(grid_step(&to), step);
        let spline = Spline::fit(&to, &from, 1.0 / side as f64).unwrap();
        let grid = GridMap::new(&spline, side, side, grid_step(&to));
        let mut worst = 0.0f64;
        for y in 0..side {
            for x in 0..side {
                let e = spline.at(x as f64 + 0.5, y as f64 + 0.5);
                let g = grid.at(x, y);
                worst = worst.max((e[0] - g[0]).hypot(e[1] - g[1]));
            }
        }
        assert!(worst < 0.3, "{side} px: grid map off by {worst} px");
        // The fixed coarsest grid would be far off on the dense ring.
        if step == 1 {
            let coarse = GridMap::new(&spline, side, side, TPS_GRID);
            let off = (0..side * side)
                .map(|i| {
                    let (e, g) = (
                        spline.at((i % side) as f64 + 0.5, (i / side) as f64 + 0.5),
                        coarse.at(i % side, i / side),
                    );
                    (e[0] - g[0]).hypot(e[1] - g[1])
                })
                .fold(0.0, f64::max);
            assert!(off > 1.0, "{off}");
        }
        // And the spline interpolates its control points.
        for (p, q) in to.iter().zip(&from) {
            let e = spline.at(p[0], p[1]);
            assert!((e[0] - q[0]).hypot(e[1] - q[1]) < 1e-9);
        }
    }
}

/// Every value a pixel of the piecewise-affine warp may take, computed
/// the slow way: each destination triangle that holds the pixel centre
/// (barycentric coordinates, a 1e-9 tolerance), mapped back by those
/// coordinates and sampled by the textbook clamped bilinear rule; the
/// dissolve in place where none does.
fn candidates(
    shape: &Shape,
    tris: &[[u32; 3]],
    a: &[f64],
    b: &[f64],
    t: f64,
) -> Vec<Vec<Vec<f64>>> {
    let (w, h, c, _) = image_of(shape, "warp").unwrap();
    let p = w * h * c;
    let (ca, cb) = (controls(w, h, p, a), controls(w, h, p, b));
    let pt: Vec<[f64; 2]> = ca
        .iter()
        .zip(&cb)
        .map(|(x, y)| [(1.0 - t) * x[0] + t * y[0], (1.0 - t) * x[1] + t * y[1]])
        .collect();
    let s = t.clamp(0.0, 1.0);
    let bilinear = |px: &[f64], x: f64, y: f64, ch: usize| {
        let u = (x - 0.5).clamp(0.0, (w - 1) as f64);
        let v = (y - 0.5).clamp(0.0, (h - 1) as f64);
        let (i, j) = (u.floor() as usize, v.floor() as usize);
        let (i1, j1) = ((i + 1).min(w - 1), (j + 1).min(h - 1));
        let (fu, fv) = (u - i as f64, v - j as f64);
        let at = |i: usize, j: usize| px[(j * w + i) * c + ch];
        (1.0 - fv) * ((1.0 - fu) * at(i, j) + fu * at(i1, j))
            + fv * ((1.0 - fu) * at(i, j1) + fu * at(i1, j1))
    };
    let mut all = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let q = [x as f64 + 0.5, y as f64 + 0.5];
            let mut found = Vec::new();
            for tri in tris {
                let d = tri.map(|v| pt[v as usize]);
                let area = orient(d[0], d[1], d[2]);
                if area == 0.0 {
                    continue;
                }
                let l = [
                    orient(q, d[1], d[2]) / area,
                    orient(d[0], q, d[2]) / area,
                    orient(d[0], d[1], q) / area,
                ];
                if l.iter().any(|&l| l < -1e-9) {
                    continue;
                }
                let back = |cs: &[[f64; 2]]| {
                    let v = tri.map(|v| cs[v as usize]);
                    [
                        l[0] * v[0][0] + l[1] * v[1][0] + l[2] * v[2][0],
                        l[0] * v[0][1] + l[1] * v[1][1] + l[2] * v[2][1],
                    ]
                };
                let (xa, xb) = (back(&ca), back(&cb));
                found.push(
                    (0..c)
                        .map(|ch| {
                            (1.0 - s) * bilinear(a, xa[0], xa[1], ch)
                                + s * bilinear(b, xb[0], xb[1], ch)
                        })
                        .collect(),
                );
            }
            if found.is_empty() {
                let at = (y * w + x) * c;
                found.push(
                    (0..c)
                        .map(|ch| (1.0 - s) * a[at + ch] + s * b[at + ch])
                        .collect(),
                );
            }
            all.push(found);
        }
    }
    all
}

/// The fast paths (fixed-point taps inside, clamped taps near the
/// border, the shared-edge trimming, and the run search of a fold-over)
/// against [`candidates`], on an RGB image with landmarks near the border,
/// in between (no fold) and extrapolated far enough to fold.
#[test]
fn the_affine_warp_matches_the_slow_per_pixel_warp() {
    let (w, h) = (97, 61);
    let texture = |phase: f64| {
        let mut px = Vec::with_capacity(w * h * 3);
        for y in 0..h {
            for x in 0..w {
                let (u, v) = (x as f64 / 7.0 + phase, y as f64 / 5.0);
                px.extend([u.sin(), v.cos(), (u + v).sin() * 0.5]);
            }
        }
        px
    };
    let ma = [
        [3.0, 4.0],
        [50.0, 2.5],
        [94.0, 10.0],
        [30.0, 30.0],
        [70.0, 40.0],
        [10.0, 58.0],
    ];
    let mb = [
        [5.0, 8.0],
        [47.0, 5.0],
        [92.0, 6.0],
        [36.0, 27.0],
        [64.0, 45.0],
        [6.0, 55.0],
    ];
    let a = Object::image_with_landmarks(w, h, 3, texture(0.0), &ma).unwrap();
    let b = Object::image_with_landmarks(w, h, 3, texture(1.7), &mb).unwrap();
    let warp = Warp::prepared(WarpField::Affine, a.shape(), a.values()).unwrap();
    let mut out = vec![0.0; a.values().len()];
    let mut folded_somewhere = false;
    for t in [0.3, 0.5, 0.9, 4.0, -3.0] {
        warp.morph_into(a.shape(), a.values(), b.values(), t, &mut out)
            .unwrap();
        let all = candidates(a.shape(), warp.triangles(), a.values(), b.values(), t);
        for (i, cands) in all.iter().enumerate() {
            folded_somewhere |= cands.len() > 2;
            let got = &out[i * 3..i * 3 + 3];
            let best = cands
                .iter()
                .map(|c| {
                    c.iter()
                        .zip(got)
                        .map(|(x, y)| (x - y).abs())
                        .fold(0.0, f64::max)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(
                best < 1e-7,
                "t = {t}, pixel {i}: {got:?} is none of {cands:?}"
            );
        }
    }
    assert!(folded_somewhere, "the extrapolations fold the warp");
}

#[test]
fn the_call_free_floor_is_f64_floor() {
    let mut cases = vec![
        0.0,
        -0.0,
        1.0 - f64::EPSILON,
        -1.0 + f64::EPSILON / 2.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    // Integers of every size up to past 2^53, and a fraction off each.
    for p in 0..60 {
        let n = (1u64 << p) as f64;
        for off in [-0.75, -0.5, -1.0 / 3.0, 0.0, 0.25, 0.5, 0.999] {
            cases.extend([n + off, -(n + off), n * 0.7 + off, -(n * 0.7 + off)]);
        }
    }
    for x in cases {
        assert_eq!(floor(x), x.floor(), "floor({x})");
    }
    assert!(floor(f64::NAN).is_nan());
}

#[test]
fn bad_landmarks_are_named() {
    let flat = |x: f64, _| x * 0.01;
    let a = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0], [16.0, 24.0]]);
    // Too many for the thin-plate spline's dense system.
    let many: Vec<[f64; 2]> = (0..=MAX_TPS_LANDMARKS)
        .map(|i| [1.0 + (i % 60) as f64 * 0.5, 1.0 + (i / 60) as f64 * 0.5])
        .collect();
    let dense = image(32, 32, flat, &many);
    let e = Warp::thin_plate()
        .prepare(dense.shape(), dense.values())
        .unwrap_err();
    assert!(
        matches!(&e, CoreError::Invalid { field, reason } if field == "bases[0].landmarks" && reason.contains("at most 512")),
        "{e}"
    );
    assert!(Warp::affine()
        .prepare(dense.shape(), dense.values())
        .is_ok());
    // Too few.
    let two = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0]]);
    let e = Warp::affine()
        .prepare(two.shape(), two.values())
        .unwrap_err();
    assert!(
        matches!(&e, CoreError::Invalid { field, .. } if field == "bases[0].landmarks"),
        "{e}"
    );
    // None.
    let plain = Object::image(4, 4, 1, vec![0.0; 16]).unwrap();
    assert!(Warp::affine()
        .prepare(plain.shape(), plain.values())
        .is_err());
    // A repeat, and one on a corner.
    let rep = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0], [8.0, 8.0]]);
    let e = Warp::affine()
        .prepare(rep.shape(), rep.values())
        .unwrap_err();
    assert!(
        matches!(&e, CoreError::Invalid { field, .. } if field == "bases[0].landmarks[2]"),
        "{e}"
    );
    let corner = image(32, 32, flat, &[[8.0, 8.0], [32.0, 32.0], [16.0, 24.0]]);
    let e = Warp::affine()
        .prepare(corner.shape(), corner.values())
        .unwrap_err();
    assert!(
        matches!(&e, CoreError::Invalid { field, .. } if field == "bases[0].landmarks[1]"),
        "{e}"
    );
    // Outside the image.
    let e = Object::image_with_landmarks(4, 4, 1, vec![0.0; 16], &[[1.0, 1.0], [4.5, 1.0]])
        .unwrap_err();
    assert!(
        matches!(&e, CoreError::Invalid { field, .. } if field == "landmarks[1]"),
        "{e}"
    );
    // Folded over in the second base: landmark 2 crosses to the other
    // side of the line through 0 and 1.
    let folded = image(32, 32, flat, &[[8.0, 8.0], [24.0, 8.0], [16.0, 4.0]]);
    let e = crate::space::Space::new(
        vec![a.clone(), folded],
        Arc::new(Warp::affine()),
        Arc::new(crate::distance::L2),
    )
    .unwrap_err();
    assert!(
        matches!(&e, CoreError::Invalid { field, .. } if field.starts_with("bases[1].landmarks[")),
        "{e}"
    );
    // A count mismatch is the shape's.
    let four = image(
        32,
        32,
        flat,
        &[[8.0, 8.0], [24.0, 8.0], [16.0, 24.0], [16.0, 16.0]],
    );
    let e = crate::space::Space::new(
        vec![a, four],
        Arc::new(Warp::affine()),
        Arc::new(crate::distance::L2),
    )
    .unwrap_err();
    assert!(
        matches!(&e, CoreError::Invalid { field, .. } if field == "bases[1].landmarks"),
        "{e}"
    );
}

#[test]
fn synthesis_puts_the_landmarks_at_the_weighted_mean() {
    let bases: Vec<Object> = [
        ([30.0, 24.0], 6.0),
        ([34.0, 26.0], 8.0),
        ([32.0, 22.0], 7.0),
    ]
    .iter()
    .map(|&(c, r)| image(64, 48, disc(c, r), &ring(c, r, 8)))
    .collect();
    let space = crate::space::Space::new(
        bases.clone(),
        Arc::new(Warp::affine()),
        Arc::new(crate::distance::L2),
    )
    .unwrap();
    let w = [0.2, 0.5, 0.3];
    let out = space.synthesize(&w).unwrap().values;
    let p = 64 * 48;
    for j in 0..9 {
        for k in 0..2 {
            let want: f64 = bases
                .iter()
                .zip(w)
                .map(|(b, w)| w * b.values()[p + 2 * j + k])
                .sum();
            assert!((out[p + 2 * j + k] - want).abs() < 1e-12);
        }
    }
}

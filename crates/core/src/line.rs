//! One-dimensional minimisation along a morph line: the seed's w(A, B, C)
//! (5.5.2), by a bracketing step and Brent's method [Brent 1973].
//!
//! The seed only needs the minimum to be a unique local one; it may lie
//! outside [0, 1] (extrapolation), so the search starts from the bracket
//! guess {0, 1} and walks downhill with golden-ratio steps until the minimum
//! is enclosed. argmin's `BrentOpt` needs the bracket up front, so this small
//! implementation does both and is tested against known minima below.

use crate::error::Result;

/// Golden ratio used to grow the bracket.
const GOLD: f64 = 1.618_033_988_749_895;
/// Largest parabolic step relative to the bracket (Numerical Recipes' GLIMIT).
const GROW_LIMIT: f64 = 100.0;
/// Bracketing gives up past this |t|: the function has no minimum in reach
/// (it decreases without bound, or is flat), and the best point found is used.
const T_LIMIT: f64 = 1e8;
/// Brent iterations at most; it converges in far fewer on smooth functions.
const MAX_ITER: usize = 200;

/// Result of a line minimisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineMin {
    /// The minimising parameter.
    pub t: f64,
    /// The function value there.
    pub value: f64,
    /// How many times the function was evaluated.
    pub evaluations: u64,
    /// False when no bracket was found within `T_LIMIT` or the iterations ran out.
    pub converged: bool,
}

/// Minimises `f` over all of R, starting from the guesses 0 and 1.
/// `tol` is the relative tolerance on t (use about sqrt(eps) or more).
pub fn minimize(f: impl FnMut(f64) -> Result<f64>, tol: f64) -> Result<LineMin> {
    minimize_from(f, 0.0, 1.0, tol)
}

/// Minimises `f` over all of R, starting from the guesses `a` and `b`
/// (their distance sets the first step; the bracket then grows as needed).
pub fn minimize_from(
    mut f: impl FnMut(f64) -> Result<f64>,
    a: f64,
    b: f64,
    tol: f64,
) -> Result<LineMin> {
    let mut evals = 0u64;
    let mut eval = |t: f64| -> Result<f64> {
        evals += 1;
        f(t)
    };
    let (mut a, mut b) = (a, b);
    let (mut fa, mut fb) = (eval(a)?, eval(b)?);
    if fb > fa {
        std::mem::swap(&mut a, &mut b);
        std::mem::swap(&mut fa, &mut fb);
    }
    let mut c = b + GOLD * (b - a);
    let mut fc = eval(c)?;
    // Walk downhill (Numerical Recipes' mnbrak) until fb < fc.
    let mut bracketed = true;
    while fb > fc {
        if c.abs() > T_LIMIT {
            bracketed = false;
            break;
        }
        let r = (b - a) * (fb - fc);
        let q = (b - c) * (fb - fa);
        let denom = 2.0 * (q - r).abs().max(1e-20).copysign(q - r);
        let mut u = b - ((b - c) * q - (b - a) * r) / denom;
        let ulim = b + GROW_LIMIT * (c - b);
        let mut fu;
        if (b - u) * (u - c) > 0.0 {
            fu = eval(u)?;
            if fu < fc {
                a = b;
                fa = fb;
                b = u;
                fb = fu;
                break;
            } else if fu > fb {
                c = u;
                fc = fu;
                break;
            }
            u = c + GOLD * (c - b);
            fu = eval(u)?;
        } else if (c - u) * (u - ulim) > 0.0 {
            fu = eval(u)?;
            if fu < fc {
                b = c;
                fb = fc;
                c = u;
                fc = fu;
                u = c + GOLD * (c - b);
                fu = eval(u)?;
            }
        } else if (u - ulim) * (ulim - c) >= 0.0 {
            u = ulim;
            fu = eval(u)?;
        } else {
            u = c + GOLD * (c - b);
            fu = eval(u)?;
        }
        a = b;
        fa = fb;
        b = c;
        fb = fc;
        c = u;
        fc = fu;
    }
    let _ = fa;
    if !bracketed {
        return Ok(LineMin {
            t: c,
            value: fc,
            evaluations: evals,
            converged: false,
        });
    }
    let (lo, hi) = if a < c { (a, c) } else { (c, a) };
    let mut m = brent(&mut eval, lo, hi, b, fb, tol)?;
    m.evaluations = evals;
    Ok(m)
}

/// Brent's method on the bracket lo < x < hi with f(x) below both ends.
fn brent(
    f: &mut impl FnMut(f64) -> Result<f64>,
    lo: f64,
    hi: f64,
    x0: f64,
    fx0: f64,
    tol: f64,
) -> Result<LineMin> {
    const CGOLD: f64 = 0.381_966_011_250_105;
    const ZEPS: f64 = 1e-18;
    let (mut a, mut b) = (lo, hi);
    let (mut x, mut w, mut v) = (x0, x0, x0);
    let (mut fx, mut fw, mut fv) = (fx0, fx0, fx0);
    let (mut d, mut e) = (0.0f64, 0.0f64);
    for _ in 0..MAX_ITER {
        let xm = 0.5 * (a + b);
        let tol1 = tol * x.abs() + ZEPS;
        let tol2 = 2.0 * tol1;
        if (x - xm).abs() <= tol2 - 0.5 * (b - a) {
            return Ok(LineMin {
                t: x,
                value: fx,
                evaluations: 0,
                converged: true,
            });
        }
        if e.abs() > tol1 {
            // Try a parabola through x, w, v.
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            }
            q = q.abs();
            let etemp = e;
            e = d;
            if p.abs() >= (0.5 * q * etemp).abs() || p <= q * (a - x) || p >= q * (b - x) {
                e = if x >= xm { a - x } else { b - x };
                d = CGOLD * e;
            } else {
                d = p / q;
                let u = x + d;
                if u - a < tol2 || b - u < tol2 {
                    d = tol1.copysign(xm - x);
                }
            }
        } else {
            e = if x >= xm { a - x } else { b - x };
            d = CGOLD * e;
        }
        let u = if d.abs() >= tol1 {
            x + d
        } else {
            x + tol1.copysign(d)
        };
        let fu = f(u)?;
        if fu <= fx {
            if u >= x {
                a = x;
            } else {
                b = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                a = u;
            } else {
                b = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    Ok(LineMin {
        t: x,
        value: fx,
        evaluations: 0,
        converged: false,
    })
}

/// The default relative tolerance on t: about sqrt(machine epsilon), below
/// which function differences near a smooth minimum are rounding noise.
pub const DEFAULT_TOL: f64 = 1.5e-8;

#[cfg(test)]
mod tests {
    use super::*;

    fn min_of(f: impl Fn(f64) -> f64) -> LineMin {
        minimize(|t| Ok(f(t)), 1e-10).unwrap()
    }

    #[test]
    fn finds_minima_inside_and_outside_the_unit_interval() {
        for &t0 in &[0.3, -7.25, 42.0, 1e4, -3e5, 0.0, 1.0] {
            let m = min_of(|t| (t - t0) * (t - t0) + 2.0);
            assert!(m.converged, "{t0}");
            assert!(
                (m.t - t0).abs() <= 1e-6 * (1.0 + t0.abs()),
                "t0 {t0} found {}",
                m.t
            );
            assert!((m.value - 2.0).abs() < 1e-12);
        }
    }

    #[test]
    fn non_smooth_and_non_quadratic_minima() {
        // |t - 2.5|: a V-shaped minimum (l1 distance along a line).
        let m = min_of(|t| (t - 2.5).abs());
        assert!((m.t - 2.5).abs() < 1e-8, "{}", m.t);
        // cosh(t - 0.7): smooth, not a parabola.
        let m = min_of(|t| (t - 0.7).cosh());
        assert!((m.t - 0.7).abs() < 1e-6, "{}", m.t);
        // sqrt of a quadratic, as the l2 distance along a linear morph line.
        let m = min_of(|t| ((t + 3.0) * (t + 3.0) * 4.0 + 1.0).sqrt());
        assert!((m.t + 3.0).abs() < 1e-6, "{}", m.t);
    }

    #[test]
    fn unbounded_and_flat_functions_stop() {
        let m = min_of(|t| -t);
        assert!(!m.converged);
        assert!(m.evaluations < 200);
        let m = min_of(|_| 1.0);
        assert_eq!(m.value, 1.0);
        assert!(m.evaluations < 400);
    }
}

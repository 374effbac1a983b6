//! Analysis: the weights of the space's object closest to a target (5.5.2).

mod least_squares;
mod projection;

use std::fmt;

use crate::control::Control;
use crate::error::{CoreError, Result};
use crate::space::Space;

/// An analysis method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// `least_squares` for linear l2 spaces, `projection` for other linear ones.
    Auto,
    /// The exact least-squares solution of a linear morph with l2.
    LeastSquares,
    /// The seed's black-box method for linear spaces: axis projections and M+ (5.5.3).
    Projection,
}

impl Method {
    /// The stable API name.
    pub fn as_str(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::LeastSquares => "least_squares",
            Method::Projection => "projection",
        }
    }

    /// Parses the API name.
    pub fn parse(s: &str) -> Option<Method> {
        match s {
            "auto" => Some(Method::Auto),
            "least_squares" => Some(Method::LeastSquares),
            "projection" => Some(Method::Projection),
            _ => None,
        }
    }

    /// All API names.
    pub const NAMES: &'static [&'static str] = &["auto", "least_squares", "projection"];
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// What an analysis found.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The method that ran (never `Auto`).
    pub method: Method,
    /// Barycentric weights x0..x(n-1), summing to 1.
    pub weights: Vec<f64>,
    /// Coordinates x1..x(n-1) with B0 as zero.
    pub coordinates: Vec<f64>,
    /// d(C, synthesis at `weights`): what the user gets.
    pub distance: f64,
    /// Black-box morph evaluations used by this analysis (cached work excluded).
    pub morph_evaluations: u64,
    /// Distance evaluations used by this analysis.
    pub distance_evaluations: u64,
}

impl Space {
    /// The method `Auto` stands for on this space, or an error naming why the
    /// requested one does not apply.
    pub fn resolve_method(&self, method: Method) -> Result<Method> {
        let resolved = match method {
            Method::Auto if self.is_linear() && self.distance().is_l2() => Method::LeastSquares,
            Method::Auto if self.is_linear() => Method::Projection,
            Method::Auto => {
                return Err(CoreError::NotApplicable {
                    method: "auto".into(),
                    reason: format!(
                        "morph `{}` is not linear and this build has no non-linear analysis",
                        self.morph().name()
                    ),
                })
            }
            m => m,
        };
        match resolved {
            Method::LeastSquares if !(self.is_linear() && self.distance().is_l2()) => {
                Err(CoreError::NotApplicable {
                    method: resolved.as_str().into(),
                    reason: format!(
                        "least squares needs the linear morph with the l2 distance, this space has `{}` with `{}`",
                        self.morph().name(),
                        self.distance().name()
                    ),
                })
            }
            Method::Projection if !self.is_linear() => Err(CoreError::NotApplicable {
                method: resolved.as_str().into(),
                reason: format!(
                    "axis projection is valid only in linear spaces (5.5.3), morph `{}` is not linear",
                    self.morph().name()
                ),
            }),
            m => Ok(m),
        }
    }

    /// Finds the weights of the object of this space closest to `target`.
    pub fn analyze(&self, target: &[f64], method: Method, control: &Control) -> Result<Analysis> {
        self.check_values(target).map_err(|e| e.within("object"))?;
        match self.resolve_method(method)? {
            Method::LeastSquares => self.analyze_least_squares(target),
            Method::Projection => self.analyze_projection(target, control),
            Method::Auto => unreachable!("resolve_method never returns Auto"),
        }
    }
}

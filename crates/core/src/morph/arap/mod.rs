//! As-rigid-as-possible shape interpolation (Alexa, Cohen-Or, Levin 2000) for
//! 2-D meshes, and its 3-D form with deformation gradients (Sumner and Popovic
//! 2004) and a Poisson vertex solve (Xu et al. 2005).
//!
//! Per face, the affine map A from source to target is split by polar
//! decomposition A = R S and interpolated as A(t) = R(t) ((1 - t) I + t S),
//! R(t) = R(t theta) in 2-D (angles unwrapped across neighbouring faces) and
//! slerp(I, R, t) in 3-D. Vertices then minimise
//!     sum_f area_f |(V_f - A_f(t) D_f) G_f^(1/2)|_F^2,
//! D_f the source edge matrix [p1 - p0, p2 - p0] and G_f = (D_f^T D_f)^-1, which
//! is the Frobenius distance between A_f(t) and the map the new triangle makes,
//! restricted to the face's plane; in 2-D it is exactly ACL 2000's energy
//! (area-weighted, so that it does not depend on the mesh resolution). Its
//! matrix is the cotangent Laplacian of the source: it depends on the source
//! only, so it is factored once (sparse Cholesky with AMD ordering) and
//! cached per source; a morph at a new t costs right-hand sides and two
//! triangular solves. One vertex per connected component is pinned and the
//! component then translated so that its centroid moves linearly.

mod components;
mod factor;
mod frames;
mod polar;
mod stiffness;
mod triangulate;
mod walk;

use std::sync::{Arc, Mutex};

pub use factor::{ArapFactor, Stretch};
pub use triangulate::triangulate;

use super::{Morph, Prepared};
use crate::error::{CoreError, Result};
use crate::object::Shape;

/// How many sources' factors one morph instance keeps (one per base of its space).
const CACHE_CAPACITY: usize = 64;
/// The `arap` morph for meshes (2-D and 3-D). For polygons see
/// [`ArapPolygon`], which [`Morph::prepare`] builds from the space's B0.
#[derive(Debug, Default)]
pub struct Arap {
    cache: Mutex<Vec<Arc<ArapFactor>>>,
    /// How the per-face stretch is interpolated (`arap`: linearly).
    stretch: Stretch,
    /// Factors built since this instance was made: a cached analysis builds
    /// one per base its chains start from, not one per evaluation.
    built: std::sync::atomic::AtomicU64,
}

pub(super) fn fail(reason: impl Into<String>) -> CoreError {
    CoreError::Morph {
        morph: "arap".into(),
        reason: reason.into(),
    }
}

/// Dimension, vertex count and faces of a mesh shape.
pub(super) type MeshParts<'a> = (usize, usize, &'a Arc<[[u32; 3]]>);

pub(super) fn mesh_parts(shape: &Shape) -> Result<MeshParts<'_>> {
    match shape {
        Shape::Mesh {
            dim,
            vertices,
            faces,
        } => Ok((*dim, *vertices, faces)),
        other => Err(CoreError::invalid(
            "morph",
            format!("`arap` morphs meshes and polygons, not {}", other.kind()),
        )),
    }
}

impl Arap {
    /// A new morph with an empty factor cache.
    pub fn new() -> Self {
        Arap::default()
    }

    /// The same machinery with the stretch interpolated by `stretch` (the
    /// 3-D `intrinsic` uses [`Stretch::Geodesic`]).
    pub fn with_stretch(stretch: Stretch) -> Self {
        Arap {
            stretch,
            ..Arap::default()
        }
    }

    /// Factors this instance has built (cache misses).
    pub fn factors_built(&self) -> u64 {
        self.built.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// The cached factor of `source` (built on first use).
    pub fn factor(&self, shape: &Shape, source: &[f64]) -> Result<Arc<ArapFactor>> {
        let (_, _, faces) = mesh_parts(shape)?;
        {
            let mut cache = self.cache.lock().expect("arap cache lock");
            if let Some(i) = cache.iter().position(|f| {
                (Arc::ptr_eq(&f.faces_all, faces) || f.faces_all == *faces) && f.source == source
            }) {
                // Most recently used last.
                let f = cache.remove(i);
                cache.push(f.clone());
                return Ok(f);
            }
        }
        let f = Arc::new(ArapFactor::new(shape, source)?);
        self.built
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut cache = self.cache.lock().expect("arap cache lock");
        if cache.len() >= CACHE_CAPACITY {
            cache.remove(0);
        }
        cache.push(f.clone());
        Ok(f)
    }
}

impl Morph for Arap {
    /// Measured with the factor cached: about 12 us a call (right-hand side
    /// set-up) and 65 ns a value (rotations and the triangular solves).
    fn evaluation_seconds(&self, values: usize) -> f64 {
        1.2e-5 + 6.5e-8 * values as f64
    }

    fn name(&self) -> &'static str {
        "arap"
    }

    fn prepare(&self, shape: &Shape, reference: &[f64]) -> Result<Prepared> {
        match shape {
            Shape::Mesh { .. } => Ok(Prepared::Itself),
            Shape::Polygon { .. } => Ok(Prepared::Specialised(Arc::new(ArapPolygon::new(
                reference,
            )?))),
            other => Err(CoreError::invalid(
                "morph",
                format!("`arap` morphs meshes and polygons, not {}", other.kind()),
            )),
        }
    }

    fn morph_into(
        &self,
        shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        self.factor(shape, a)?.morph_with(b, t, self.stretch, out)
    }
}

/// `arap` for polygons: the interior of the space's B0 triangulated once
/// (constrained Delaunay, no added points) and used for every base.
#[derive(Debug)]
pub struct ArapPolygon {
    faces: Arc<[[u32; 3]]>,
    arap: Arap,
}

impl ArapPolygon {
    /// Triangulates the polygon `points` (x, y interleaved).
    pub fn new(points: &[f64]) -> Result<Self> {
        Ok(ArapPolygon {
            faces: triangulate(points)?.into(),
            arap: Arap::new(),
        })
    }

    /// The triangulation used.
    pub fn faces(&self) -> &Arc<[[u32; 3]]> {
        &self.faces
    }

    fn mesh(&self, n: usize) -> Shape {
        Shape::Mesh {
            dim: 2,
            vertices: n,
            faces: self.faces.clone(),
        }
    }
}

impl Morph for ArapPolygon {
    /// Measured with the factor cached: about 12 us a call (right-hand side
    /// set-up) and 65 ns a value (rotations and the triangular solves).
    fn evaluation_seconds(&self, values: usize) -> f64 {
        1.2e-5 + 6.5e-8 * values as f64
    }

    fn name(&self) -> &'static str {
        "arap"
    }

    fn prepare(&self, shape: &Shape, _reference: &[f64]) -> Result<Prepared> {
        super::polygons_only("this `arap`", shape)
    }

    fn morph_into(
        &self,
        _shape: &Shape,
        a: &[f64],
        b: &[f64],
        t: f64,
        out: &mut [f64],
    ) -> Result<()> {
        if self
            .faces
            .iter()
            .flatten()
            .any(|&v| 2 * v as usize >= a.len())
        {
            return Err(fail(
                "the polygon has fewer points than the triangulated one",
            ));
        }
        self.arap.morph_into(&self.mesh(a.len() / 2), a, b, t, out)
    }
}

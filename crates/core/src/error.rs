//! The core layer's one error enum.

use thiserror::Error;

/// Everything that can go wrong in the engine. The server maps each variant to
/// one problem+json `code`, in one place.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CoreError {
    /// Input that cannot form a valid object, space or request; `field` is a
    /// path such as `bases[3].values` so that a client can find it.
    #[error("{field}: {reason}")]
    Invalid { field: String, reason: String },
    /// The method cannot be used on this space (for example `least_squares`
    /// on a non-linear morph).
    #[error("method `{method}` does not apply to this space: {reason}")]
    NotApplicable { method: String, reason: String },
    /// The caller asked the computation to stop.
    #[error("the computation was canceled")]
    Canceled,
    /// An analysis used up its evaluation or time budget. Methods catch it and
    /// return their best result with `stopped` set; callers never see it.
    #[error("the analysis budget is exhausted")]
    BudgetExhausted,
    /// A morph technique could not produce an in-between object.
    #[error("morph `{morph}` failed: {reason}")]
    Morph { morph: String, reason: String },
}

impl CoreError {
    /// An `Invalid` error for `field`.
    pub fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        CoreError::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }

    /// Prefixes the field path, so that `values` found in base 3 reads
    /// `bases[3].values`.
    pub fn within(self, prefix: &str) -> Self {
        match self {
            CoreError::Invalid { field, reason } => CoreError::Invalid {
                field: if field.is_empty() {
                    prefix.to_string()
                } else {
                    format!("{prefix}.{field}")
                },
                reason,
            },
            other => other,
        }
    }
}

/// Result alias of the core layer.
pub type Result<T, E = CoreError> = std::result::Result<T, E>;

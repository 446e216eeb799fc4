//! [`Model`]: what a model selected by a scheme file says about its own
//! parameters, beside the model.

/// A parameter that fails its model's check.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamError {
    /// The field, relative to the model (`alpha`, `delta_plus.r`).
    pub field: String,
    /// What was expected and what was found.
    pub message: String,
}

impl ParamError {
    /// An error of `field`.
    pub fn new(field: &str, message: impl Into<String>) -> Self {
        ParamError {
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// The error with `prefix.` put before its field (a model inside another).
    pub fn within(mut self, prefix: &str) -> Self {
        self.field = if self.field.is_empty() {
            prefix.to_string()
        } else {
            format!("{prefix}.{}", self.field)
        };
        self
    }
}

/// Checks that `v` is finite and ≥ 0 (`symbol` names it in the message).
pub fn non_negative(v: f64, field: &str, symbol: &str) -> Option<ParamError> {
    (!(v >= 0.0 && v.is_finite()))
        .then(|| ParamError::new(field, format!("expected {symbol} ≥ 0, found {v}")))
}

/// Checks that `v` is finite and > 0 (`symbol` names it in the message).
pub fn positive(v: f64, field: &str, symbol: &str) -> Option<ParamError> {
    (!(v > 0.0 && v.is_finite()))
        .then(|| ParamError::new(field, format!("expected {symbol} > 0, found {v}")))
}

/// A model as a scheme selects it: the checks of its parameters live beside the
/// model, and so does what a zero coefficient means.
pub trait Model {
    /// The parameters that fail their checks (none by default).
    fn check(&self) -> Vec<ParamError> {
        Vec::new()
    }
    /// Whether the parameters switch the model on (default: always; a model whose
    /// coefficient is zero says no, and the scheme then leaves it out).
    fn is_on(&self) -> bool {
        true
    }
    /// The δ-like coefficient that a stability sweep varies (ξ, δ), if the model
    /// has one.
    fn strength_mut(&mut self) -> Option<&mut f64> {
        None
    }
}

/// Implements [`Model`] for a model with one coefficient, checked ≥ 0, that
/// switches the model off at zero: `coefficient_model!(Antuono, delta, "δ");`.
/// With `sweep` after the symbol, the coefficient is the one a stability sweep
/// varies ([`Model::strength_mut`]).
#[macro_export]
macro_rules! coefficient_model {
    ($t:ty, $field:ident, $symbol:literal $(, $sweep:ident)?) => {
        impl $crate::Model for $t {
            fn check(&self) -> Vec<$crate::ParamError> {
                $crate::model::non_negative(self.$field, stringify!($field), $symbol)
                    .into_iter()
                    .collect()
            }
            fn is_on(&self) -> bool {
                self.$field > 0.0
            }
            $(
                fn strength_mut(&mut self) -> Option<&mut f64> {
                    let _ = stringify!($sweep);
                    Some(&mut self.$field)
                }
            )?
        }
    };
}

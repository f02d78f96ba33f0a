//! Quantiles of the F distribution (statrs), with the inputs checked.

use crate::error::{Error, Result};
use statrs::distribution::{ContinuousCDF, FisherSnedecor};

/// The upper-ε critical value F_ε(d1, d2): P(F > F_ε) = ε for F ~ F(d1, d2).
pub fn f_critical(epsilon: f64, d1: f64, d2: f64) -> Result<f64> {
    if !(epsilon > 0.0 && epsilon < 1.0) {
        return Err(Error::BadConfidence(1.0 - epsilon));
    }
    if !(d1 >= 1.0 && d2 >= 1.0 && d1.is_finite() && d2.is_finite()) {
        return Err(Error::TooFewDegreesOfFreedom {
            d1: d1 as i64,
            d2: d2 as i64,
        });
    }
    let f = FisherSnedecor::new(d1, d2).map_err(|_| Error::TooFewDegreesOfFreedom {
        d1: d1 as i64,
        d2: d2 as i64,
    })?;
    let x = f.inverse_cdf(1.0 - epsilon);
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(Error::Numerical("the F quantile did not converge"))
    }
}

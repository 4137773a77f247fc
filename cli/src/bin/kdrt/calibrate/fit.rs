//! The least-squares fit of the paper's equation (2), `Tr = Nt * tt + Nx * tx`, over experiments.
//!
//! Each experiment is divided by its own `Tr` before fitting (`1 = Nt/Tr * tt + Nx/Tr * tx`), so
//! the fit minimises the relative residuals, the error the paper reports: a slow, shallow tree
//! does not outweigh the fast ones. The 2x2 normal equations are solved by Cramer's rule.

/// One experiment: a tree traced over the same rays.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Experiment {
    /// Wall time of the rays, in seconds.
    pub seconds: f64,
    /// Traversal steps (nodes visited).
    pub steps: f64,
    /// Ray/triangle tests.
    pub tests: f64,
}

/// The fitted costs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fit {
    /// Seconds per traversal step.
    pub tt: f64,
    /// Seconds per triangle test.
    pub tx: f64,
    /// Root mean square of `(model - Tr) / Tr` over the experiments.
    pub rms_relative_error: f64,
    /// Largest `|model - Tr| / Tr`.
    pub max_relative_error: f64,
}

impl Fit {
    /// The model's time for `steps` and `tests`.
    pub fn predict(&self, steps: f64, tests: f64) -> f64 {
        steps * self.tt + tests * self.tx
    }

    /// `tt / tx`, the builders' `traversal_over_intersection`.
    pub fn ratio(&self) -> f64 {
        self.tt / self.tx
    }
}

/// Below this ratio of the determinant to the product of the diagonal, the two columns are
/// taken as parallel (every tree has the same steps-to-tests ratio) and no fit is made.
const SINGULAR_RELATIVE: f64 = 1e-12;

/// Solves the least-squares problem `min sum (a_i x + b_i y - c_i)^2` through its normal
/// equations; `None` when the columns `a` and `b` are (numerically) parallel or empty.
pub fn least_squares_2(rows: &[(f64, f64, f64)]) -> Option<(f64, f64)> {
    let (mut aa, mut ab, mut bb, mut ac, mut bc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for &(a, b, c) in rows {
        aa += a * a;
        ab += a * b;
        bb += b * b;
        ac += a * c;
        bc += b * c;
    }
    let det = aa * bb - ab * ab;
    if det.is_nan() || det <= SINGULAR_RELATIVE * aa * bb {
        return None;
    }
    Some(((ac * bb - ab * bc) / det, (aa * bc - ab * ac) / det))
}

/// Fits `tt` and `tx` to the experiments; the error says why when no fit is possible.
pub fn fit(experiments: &[Experiment]) -> Result<Fit, String> {
    if experiments.iter().any(|e| e.seconds.is_nan() || e.seconds <= 0.0) {
        return Err("every experiment needs a positive time".into());
    }
    let rows: Vec<(f64, f64, f64)> =
        experiments.iter().map(|e| (e.steps / e.seconds, e.tests / e.seconds, 1.0)).collect();
    let (tt, tx) = least_squares_2(&rows).ok_or_else(|| {
        "the trees' traversal steps and triangle tests are proportional; vary the trees more".to_string()
    })?;
    let mut fit = Fit { tt, tx, rms_relative_error: 0.0, max_relative_error: 0.0 };
    let relative: Vec<f64> =
        experiments.iter().map(|e| (fit.predict(e.steps, e.tests) - e.seconds) / e.seconds).collect();
    fit.rms_relative_error = (relative.iter().map(|r| r * r).sum::<f64>() / relative.len() as f64).sqrt();
    fit.max_relative_error = relative.iter().fold(0.0, |m, r| m.max(r.abs()));
    Ok(fit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_system_gives_back_its_unknowns() {
        let rows = [(1.0, 2.0, 1.0 * 3.0 + 2.0 * -0.5), (4.0, 1.0, 4.0 * 3.0 - 0.5), (2.0, 7.0, 6.0 - 3.5)];
        let (x, y) = least_squares_2(&rows).unwrap();
        assert!((x - 3.0).abs() < 1e-12 && (y + 0.5).abs() < 1e-12, "{x} {y}");
    }

    #[test]
    fn an_exact_experiment_set_gives_back_tt_and_tx_with_zero_error() {
        let (tt, tx) = (27.0e-9, 19.0e-9);
        let experiments: Vec<Experiment> = [(3e7, 1e8), (5e7, 4e7), (9e7, 2e7), (2e7, 3e8)]
            .into_iter()
            .map(|(steps, tests)| Experiment { seconds: steps * tt + tests * tx, steps, tests })
            .collect();
        let fit = fit(&experiments).unwrap();
        assert!((fit.tt / tt - 1.0).abs() < 1e-9 && (fit.tx / tx - 1.0).abs() < 1e-9, "{fit:?}");
        assert!((fit.ratio() - tt / tx).abs() < 1e-9);
        assert!(fit.rms_relative_error < 1e-9 && fit.max_relative_error < 1e-9);
    }

    #[test]
    fn a_perturbed_system_reports_its_relative_error() {
        let exact = |steps: f64, tests: f64| steps * 2.0 + tests;
        let experiments = [
            Experiment { seconds: exact(1.0, 1.0) * 1.01, steps: 1.0, tests: 1.0 },
            Experiment { seconds: exact(1.0, 3.0) * 0.99, steps: 1.0, tests: 3.0 },
            Experiment { seconds: exact(3.0, 1.0), steps: 3.0, tests: 1.0 },
        ];
        let fit = fit(&experiments).unwrap();
        assert!(fit.rms_relative_error > 1e-3 && fit.rms_relative_error < 0.02, "{fit:?}");
        assert!(fit.max_relative_error >= fit.rms_relative_error);
    }

    #[test]
    fn proportional_columns_or_no_experiments_give_no_fit() {
        assert_eq!(least_squares_2(&[(1.0, 2.0, 1.0), (2.0, 4.0, 3.0)]), None);
        assert_eq!(least_squares_2(&[]), None);
        let same_shape = [1.0, 2.0].map(|s| Experiment { seconds: s, steps: s, tests: 2.0 * s });
        assert!(fit(&same_shape).is_err());
        assert!(fit(&[Experiment { seconds: 0.0, steps: 1.0, tests: 1.0 }]).is_err());
    }
}

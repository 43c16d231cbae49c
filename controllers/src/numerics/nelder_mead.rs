//! Nelder–Mead simplex minimisation (used by the KL refinement of the surface, docs/methods.md §H.4).
//! Standard coefficients (reflection 1, expansion 2, contraction ½, shrink ½). Non-finite objective
//! values count as +∞, so invalid parameters (e.g. r ≥ 2R) are simply rejected by the simplex.

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NmOptions {
    pub max_evaluations: usize,
    /// Stop when max |f_i − f_best| ≤ f_tolerance · (1 + |f_best|) (relative for large values, absolute
    /// near 0) and every vertex is within x_tolerance of the best in every coordinate.
    pub f_tolerance: f64,
    pub x_tolerance: f64,
}

impl Default for NmOptions {
    fn default() -> Self {
        Self { max_evaluations: 3000, f_tolerance: 1e-10, x_tolerance: 1e-8 }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct NmResult {
    pub x: Vec<f64>,
    pub f: f64,
    pub evaluations: usize,
    pub converged: bool,
}

pub fn nelder_mead<F: FnMut(&[f64]) -> f64>(mut f: F, x0: &[f64], steps: &[f64], opts: NmOptions) -> NmResult {
    let n = x0.len();
    let mut evals = 0usize;
    let mut eval = |x: &[f64], evals: &mut usize| {
        *evals += 1;
        let v = f(x);
        if v.is_finite() {
            v
        } else {
            f64::INFINITY
        }
    };
    let mut simplex: Vec<Vec<f64>> = vec![x0.to_vec()];
    for i in 0..n {
        let mut v = x0.to_vec();
        v[i] += steps[i];
        simplex.push(v);
    }
    let mut fs: Vec<f64> = simplex.iter().map(|x| eval(x, &mut evals)).collect();
    let mut converged = false;
    while evals < opts.max_evaluations {
        let mut order: Vec<usize> = (0..=n).collect();
        order.sort_by(|&a, &b| fs[a].total_cmp(&fs[b]));
        simplex = order.iter().map(|&i| simplex[i].clone()).collect();
        fs = order.iter().map(|&i| fs[i]).collect();
        let f_spread = fs.iter().map(|v| (v - fs[0]).abs()).fold(0.0, f64::max);
        let x_spread =
            simplex.iter().flat_map(|v| v.iter().zip(&simplex[0]).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
        if f_spread <= opts.f_tolerance * (1.0 + fs[0].abs()) && x_spread <= opts.x_tolerance {
            converged = true;
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|j| simplex[..n].iter().map(|v| v[j]).sum::<f64>() / n as f64).collect();
        let along = |t: f64| -> Vec<f64> { (0..n).map(|j| centroid[j] + t * (simplex[n][j] - centroid[j])).collect() };
        let xr = along(-1.0);
        let fr = eval(&xr, &mut evals);
        if fr < fs[0] {
            let xe = along(-2.0);
            let fe = eval(&xe, &mut evals);
            (simplex[n], fs[n]) = if fe < fr { (xe, fe) } else { (xr, fr) };
        } else if fr < fs[n - 1] {
            (simplex[n], fs[n]) = (xr, fr);
        } else {
            let (xc, fc) = if fr < fs[n] {
                let x = along(-0.5);
                let v = eval(&x, &mut evals);
                (x, v)
            } else {
                let x = along(0.5);
                let v = eval(&x, &mut evals);
                (x, v)
            };
            if fc < fs[n].min(fr) {
                (simplex[n], fs[n]) = (xc, fc);
            } else {
                for i in 1..=n {
                    simplex[i] = (0..n).map(|j| simplex[0][j] + 0.5 * (simplex[i][j] - simplex[0][j])).collect();
                    fs[i] = eval(&simplex[i], &mut evals);
                }
            }
        }
    }
    let best = (0..=n).min_by(|&a, &b| fs[a].total_cmp(&fs[b])).unwrap_or(0);
    NmResult { x: simplex[best].clone(), f: fs[best], evaluations: evals, converged }
}

//! The search behind texture evolution: a Gaussian over the normalized
//! parameter space whose mean moves toward the user's picks and whose
//! covariance is learned from them, after CMA-ES (Hansen): rank-μ and
//! rank-one (evolution path) covariance updates and cumulative step-size
//! adaptation. Picks far from the mean widen the step, picks that agree
//! narrow it; the covariance captures correlated parameters. This is the
//! chapter's open problem, answered: it accounts for past explorations (the
//! paths and the covariance remember them) and compensates for parameter
//! correlations.

use crate::hash::SplitMix64;

/// A symmetric matrix, row-major, `n` × `n`.
#[derive(Clone, Debug, PartialEq)]
pub struct SymMatrix {
    /// Side.
    pub n: usize,
    /// Entries, row-major.
    pub a: Vec<f64>,
}

impl SymMatrix {
    /// The identity.
    #[must_use]
    pub fn identity(n: usize) -> Self {
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[i * n + i] = 1.0;
        }
        Self { n, a }
    }

    /// Entry (i, j).
    #[must_use]
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }

    /// The lower-triangular Cholesky factor L with L Lᵀ = self, with a
    /// small jitter added to the diagonal if it is not positive definite.
    #[must_use]
    pub fn cholesky(&self) -> Vec<f64> {
        let n = self.n;
        let mut jitter = 0.0;
        loop {
            let mut l = vec![0.0; n * n];
            let mut ok = true;
            'rows: for i in 0..n {
                for j in 0..=i {
                    let mut sum = self.get(i, j) + if i == j { jitter } else { 0.0 };
                    for k in 0..j {
                        sum -= l[i * n + k] * l[j * n + k];
                    }
                    if i == j {
                        if sum <= 1e-12 {
                            ok = false;
                            break 'rows;
                        }
                        l[i * n + i] = sum.sqrt();
                    } else {
                        l[i * n + j] = sum / l[j * n + j];
                    }
                }
            }
            if ok {
                return l;
            }
            jitter = if jitter == 0.0 { 1e-10 } else { jitter * 10.0 };
        }
    }

    /// The unit eigenvector of the largest eigenvalue (power iteration).
    #[must_use]
    pub fn principal_axis(&self) -> Vec<f64> {
        let n = self.n;
        let mut v: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.01).collect();
        for _ in 0..500 {
            let mut w = vec![0.0; n];
            for i in 0..n {
                for j in 0..n {
                    w[i] += self.get(i, j) * v[j];
                }
            }
            let norm = w.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-300);
            v = w.into_iter().map(|x| x / norm).collect();
        }
        v
    }
}

/// Solves L x = b for lower-triangular L.
fn forward_solve(l: &[f64], n: usize, b: &[f64]) -> Vec<f64> {
    let mut x = vec![0.0; n];
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= l[i * n + k] * x[k];
        }
        x[i] = s / l[i * n + i];
    }
    x
}

/// The adaptive Gaussian search.
#[derive(Clone, Debug, PartialEq)]
pub struct Search {
    /// Current mean, one value per gene (normalized: 0 to 1 is the
    /// suggested range).
    pub mean: Vec<f64>,
    /// Overall step size.
    pub sigma: f64,
    /// Learned covariance shape.
    pub covariance: SymMatrix,
    path_sigma: Vec<f64>,
    path_c: Vec<f64>,
}

/// Step size bounds in normalized units.
const SIGMA_MIN: f64 = 0.01;
const SIGMA_MAX: f64 = 0.6;

impl Search {
    /// A search around `mean` with step `sigma`.
    #[must_use]
    pub fn new(mean: Vec<f64>, sigma: f64) -> Self {
        let n = mean.len();
        Self {
            mean,
            sigma: sigma.clamp(SIGMA_MIN, SIGMA_MAX),
            covariance: SymMatrix::identity(n),
            path_sigma: vec![0.0; n],
            path_c: vec![0.0; n],
        }
    }

    /// Genes.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.mean.len()
    }

    /// One candidate: mean + σ L z, z standard normal; genes clamped to
    /// [-0.25, 1.25] (a little beyond the suggested ranges).
    pub fn sample(&self, rng: &mut SplitMix64) -> Vec<f64> {
        let n = self.dim();
        let l = self.covariance.cholesky();
        let z: Vec<f64> = (0..n).map(|_| rng.next_gaussian()).collect();
        (0..n)
            .map(|i| {
                let lz: f64 = (0..=i).map(|k| l[i * n + k] * z[k]).sum();
                (self.mean[i] + self.sigma * lz).clamp(-0.25, 1.25)
            })
            .collect()
    }

    /// Learns from the user's picks, best first. (The gallery size does not
    /// enter: the weights come from the picks' ranks alone.)
    pub fn update(&mut self, picks_best_first: &[Vec<f64>]) {
        let n = self.dim();
        let mu = picks_best_first.len();
        if mu == 0 || n == 0 {
            return;
        }
        // Log-rank weights, normalized.
        let raw: Vec<f64> = (0..mu).map(|i| ((mu as f64 + 0.5).ln() - ((i + 1) as f64).ln()).max(1e-3)).collect();
        let total: f64 = raw.iter().sum();
        let w: Vec<f64> = raw.iter().map(|x| x / total).collect();
        let mu_eff = 1.0 / w.iter().map(|x| x * x).sum::<f64>();
        let nf = n as f64;
        let c_sigma = (mu_eff + 2.0) / (nf + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * ((mu_eff - 1.0) / (nf + 1.0)).sqrt().max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / nf) / (nf + 4.0 + 2.0 * mu_eff / nf);
        let c_1 = 2.0 / ((nf + 1.3).powi(2) + mu_eff);
        let c_mu = (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((nf + 2.0).powi(2) + mu_eff)).max(0.0);
        let ys: Vec<Vec<f64>> =
            picks_best_first.iter().map(|x| (0..n).map(|i| (x[i] - self.mean[i]) / self.sigma).collect()).collect();
        let y_w: Vec<f64> = (0..n).map(|i| ys.iter().zip(&w).map(|(y, wk)| wk * y[i]).sum()).collect();
        let l = self.covariance.cholesky();
        let whitened = forward_solve(&l, n, &y_w);
        let k_sigma = (c_sigma * (2.0 - c_sigma) * mu_eff).sqrt();
        for i in 0..n {
            self.path_sigma[i] = (1.0 - c_sigma) * self.path_sigma[i] + k_sigma * whitened[i];
        }
        let k_c = (c_c * (2.0 - c_c) * mu_eff).sqrt();
        for i in 0..n {
            self.path_c[i] = (1.0 - c_c) * self.path_c[i] + k_c * y_w[i];
        }
        let mut c = self.covariance.clone();
        for i in 0..n {
            for j in 0..n {
                let rank_mu: f64 = ys.iter().zip(&w).map(|(y, wk)| wk * y[i] * y[j]).sum();
                c.a[i * n + j] = (1.0 - c_1 - c_mu) * self.covariance.get(i, j)
                    + c_1 * self.path_c[i] * self.path_c[j]
                    + c_mu * rank_mu;
            }
        }
        self.covariance = c;
        for i in 0..n {
            self.mean[i] += self.sigma * y_w[i];
        }
        // Cumulative step-size adaptation: a long path (picks consistently
        // far from the mean in one direction) widens σ, a short one narrows it.
        let expected = nf.sqrt() * (1.0 - 1.0 / (4.0 * nf) + 1.0 / (21.0 * nf * nf));
        let length = self.path_sigma.iter().map(|x| x * x).sum::<f64>().sqrt();
        self.sigma = (self.sigma * ((c_sigma / d_sigma) * (length / expected - 1.0)).exp()).clamp(SIGMA_MIN, SIGMA_MAX);
    }

    /// Restarts the learning around `mean` (branching from an earlier
    /// variant), keeping the learned shape but forgetting the paths.
    pub fn recentre(&mut self, mean: Vec<f64>) {
        self.mean = mean;
        self.path_sigma.iter_mut().for_each(|x| *x = 0.0);
        self.path_c.iter_mut().for_each(|x| *x = 0.0);
    }
}

//! Tiny dense linear-algebra helpers for the oracles (row-major `Vec<Vec<f64>>`), written
//! here so that the oracles depend on nothing but `std`.
#![allow(dead_code)]
// Dense numerical kernels read more clearly with explicit indices.
#![allow(clippy::needless_range_loop)]

/// Solves `a x = b` in place by Gaussian elimination with partial pivoting; returns `x`.
/// Panics if the matrix is numerically singular (a pivot below 1e-300).
pub fn solve(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        assert!(a[p][k].abs() > 1e-300, "singular matrix in reference solve");
        a.swap(k, p);
        b.swap(k, p);
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            if f != 0.0 {
                for j in k..n {
                    a[i][j] -= f * a[k][j];
                }
                b[i] -= f * b[k];
            }
        }
    }
    let mut x = vec![0.0; n];
    for k in (0..n).rev() {
        let s: f64 = (k + 1..n).map(|j| a[k][j] * x[j]).sum();
        x[k] = (b[k] - s) / a[k][k];
    }
    x
}

/// Determinant by Gaussian elimination with partial pivoting.
pub fn det(mut a: Vec<Vec<f64>>) -> f64 {
    let n = a.len();
    let mut d = 1.0;
    for k in 0..n {
        let p = (k..n)
            .max_by(|&i, &j| a[i][k].abs().total_cmp(&a[j][k].abs()))
            .unwrap();
        if a[p][k] == 0.0 {
            return 0.0;
        }
        if p != k {
            a.swap(k, p);
            d = -d;
        }
        d *= a[k][k];
        for i in k + 1..n {
            let f = a[i][k] / a[k][k];
            for j in k..n {
                a[i][j] -= f * a[k][j];
            }
        }
    }
    d
}

/// Eigenvalues (ascending) of a real symmetric matrix by the cyclic Jacobi method.
pub fn symmetric_eigenvalues(mut a: Vec<Vec<f64>>) -> Vec<f64> {
    let n = a.len();
    for _sweep in 0..100 {
        let off: f64 = (0..n)
            .flat_map(|i| (0..n).filter(move |&j| j != i).map(move |j| (i, j)))
            .map(|(i, j)| a[i][j] * a[i][j])
            .sum();
        let diag: f64 = (0..n).map(|i| a[i][i] * a[i][i]).sum();
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for p in 0..n {
            for q in p + 1..n {
                if a[p][q].abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..n {
                    let akp = a[k][p];
                    let akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..n {
                    let apk = a[p][k];
                    let aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
            }
        }
    }
    let mut ev: Vec<f64> = (0..n).map(|i| a[i][i]).collect();
    ev.sort_by(f64::total_cmp);
    ev
}

/// Singular values (ascending) of a square matrix, as square roots of the eigenvalues of AᵀA.
/// Adequate for a 4×4 conditioning check (relative accuracy ~1e-8 on the smallest one).
pub fn singular_values(a: &[Vec<f64>]) -> Vec<f64> {
    let n = a.len();
    let ata: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| (0..n).map(|k| a[k][i] * a[k][j]).sum())
                .collect()
        })
        .collect();
    symmetric_eigenvalues(ata)
        .into_iter()
        .map(|e| e.max(0.0).sqrt())
        .collect()
}

/// Cholesky factor `l` (lower) of a symmetric positive-definite matrix, `a = l lᵀ`.
pub fn cholesky(a: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let n = a.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let s: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = a[i][i] - s;
                assert!(d > 0.0, "matrix not positive definite");
                l[i][i] = d.sqrt();
            } else {
                l[i][j] = (a[i][j] - s) / l[j][j];
            }
        }
    }
    l
}

/// Generalized symmetric eigenvalues of `k x = λ m x` (m SPD), ascending, via Cholesky
/// reduction C = L⁻¹ K L⁻ᵀ and Jacobi.
pub fn generalized_eigenvalues(k: &[Vec<f64>], m: &[Vec<f64>]) -> Vec<f64> {
    let n = k.len();
    let l = cholesky(m);
    // Y = L⁻¹ K  (forward substitution on each column)
    let mut y = vec![vec![0.0; n]; n];
    for c in 0..n {
        for i in 0..n {
            let s: f64 = (0..i).map(|j| l[i][j] * y[j][c]).sum();
            y[i][c] = (k[i][c] - s) / l[i][i];
        }
    }
    // C = Y L⁻ᵀ, i.e. Cᵀ = L⁻¹ Yᵀ
    let mut cmat = vec![vec![0.0; n]; n];
    for r in 0..n {
        for i in 0..n {
            let s: f64 = (0..i).map(|j| l[i][j] * cmat[r][j]).sum();
            cmat[r][i] = (y[r][i] - s) / l[i][i];
        }
    }
    // symmetrize against round-off
    for i in 0..n {
        for j in i + 1..n {
            let v = 0.5 * (cmat[i][j] + cmat[j][i]);
            cmat[i][j] = v;
            cmat[j][i] = v;
        }
    }
    symmetric_eigenvalues(cmat)
}

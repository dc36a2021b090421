//! Band matrices and a "twisted" factorization for solving `(A0 + E) x = b` cheaply.
//!
//! # Why this exists
//!
//! Every time step of the moving-mass simulation solves `(A0 + E) x = b`, where `A0`
//! (`a0·M + a1·C + K` of the bare beam, constrained DOFs replaced by identity rows/columns)
//! is a constant band matrix and `E` is a small dense block — the contribution of the mass —
//! that sits on the element currently under the mass and so moves and changes at every step.
//! `A0 + E` is in general non-symmetric (Coriolis terms).
//!
//! A general sparse LU (for example faer's) would refactor the whole matrix at every step.
//! [`TwistedFactor`] instead factors the constant part once, from the top *and* from the
//! bottom, and then solves each step exactly (no approximation) in `O(n·bw)` operations with
//! no allocation. (Measured elsewhere in this project, a plain banded factorization is about
//! 3× faster than faer's sparse Cholesky at these sizes, before even counting the reuse.)
//!
//! # Method
//!
//! Let `m = bw + 1` and split the indices into `T = [0, p)`, `B = [p, p + m)`,
//! `R = [p + m, n)`. Because the half-bandwidth is `bw < m`, `T` and `R` are not coupled, so
//! `A = A0 + E` is block tridiagonal in `(T, B, R)` and `E` only touches `A_BB`. Then
//!
//! ```text
//! S   = A0_BB + E − A_BT A_TT⁻¹ A_TB − A_BR A_RR⁻¹ A_RB              (dense m×m)
//! x_B = S⁻¹ (b_B − A_BT A_TT⁻¹ b_T − A_BR A_RR⁻¹ b_R)
//! x_T = A_TT⁻¹ (b_T − A_TB x_B),   x_R = A_RR⁻¹ (b_R − A_RB x_B).
//! ```
//!
//! `A_TT` is a leading and `A_RR` a trailing principal submatrix of `A0`, so both are
//! handled by factorizations of `A0` computed once:
//!
//! * top-down, `A0 = L U` (no pivoting, `L` unit lower, `U` upper), which gives
//!   `A_TT = L_TT U_TT`, `A_BT A_TT⁻¹ A_TB = L_BT U_TB` and `A_BT A_TT⁻¹ b_T = L_BT (L_TT⁻¹ b_T)`;
//! * bottom-up, `A0 = Ũ L̃` (no pivoting, `Ũ` unit upper, `L̃` lower, eliminating from the last
//!   row upwards), which gives `A_RR = Ũ_RR L̃_RR`, `A_BR A_RR⁻¹ A_RB = Ũ_BR L̃_RB` and
//!   `A_BR A_RR⁻¹ b_R = Ũ_BR (Ũ_RR⁻¹ b_R)`.
//!
//! The "Schur contributions" `−L_BT U_TB` (non-zero only on rows/columns `p..p+bw`) and
//! `−Ũ_BR L̃_RB` (non-zero only on rows/columns `p+1..p+bw+1`) are computed once for every
//! admissible `p` (on the first solve with a block), `O(n·bw²)` storage.

use std::sync::OnceLock;

use thiserror::Error;

/// Largest supported dense block size `bw + 1` of [`TwistedFactor`] (so `bw ≤ 7`).
///
/// The block is handled in fixed-size stack arrays so that solving allocates nothing.
pub const MAX_BLOCK: usize = 8;

/// A pivot `|u_kk| < PIVOT_RTOL · max_j |a_kj|` is treated as zero.
const PIVOT_RTOL: f64 = 1e-13;

/// Square `n×n` band matrix with equal lower and upper half-bandwidth `bw`:
/// `a_ij = 0` whenever `|i − j| > bw`.
///
/// Storage is row-major band layout: `a_ij` lives at `data[i·(2bw+1) + (j + bw − i)]`.
/// Slots that would fall outside the matrix (`j < 0` or `j ≥ n`) are kept at zero.
///
/// Products with half-bandwidth 1 or 3 (the axial and bending systems) read the interior rows
/// from a second copy of the band, rows interleaved in pairs (`pairs`, built on the first
/// product and dropped by every mutation), so that two rows' dot products run side by side
/// in the lanes of one vector register; see [`BandMatrix::mul_vec_add`].
#[derive(Clone, Debug)]
pub struct BandMatrix {
    n: usize,
    bw: usize,
    data: Vec<f64>,
    /// The interior rows `bw..n − bw` two by two, entry `k` of rows `i` and `i + 1` side by
    /// side: `pairs[q·2W + 2k + l] = data[(bw + 2q + l)·W + k]` (`W = 2bw + 1`, `l = 0, 1`).
    pairs: OnceLock<Vec<f64>>,
}

/// Two matrices are equal when their sizes and bands are (the product cache is not compared).
impl PartialEq for BandMatrix {
    fn eq(&self, other: &Self) -> bool {
        self.n == other.n && self.bw == other.bw && self.data == other.data
    }
}

impl BandMatrix {
    /// The `n×n` zero matrix with half-bandwidth `bw`.
    pub fn zeros(n: usize, bw: usize) -> Self {
        Self {
            n,
            bw,
            data: vec![0.0; n * (2 * bw + 1)],
            pairs: OnceLock::new(),
        }
    }

    /// Number of rows (= number of columns).
    pub fn n(&self) -> usize {
        self.n
    }

    /// Half-bandwidth: `a_ij = 0` for `|i − j| > bw`.
    pub fn bw(&self) -> usize {
        self.bw
    }

    #[inline]
    fn width(&self) -> usize {
        2 * self.bw + 1
    }

    /// Storage index of `(i, j)`, or `None` if it is outside the matrix or the band.
    #[inline]
    fn index(&self, i: usize, j: usize) -> Option<usize> {
        if i < self.n && j < self.n && i.abs_diff(j) <= self.bw {
            Some(i * self.width() + j + self.bw - i)
        } else {
            None
        }
    }

    #[inline]
    fn index_or_panic(&self, i: usize, j: usize) -> usize {
        match self.index(i, j) {
            Some(k) => k,
            None => panic!(
                "entry ({i}, {j}) is outside the {n}×{n} band matrix with half-bandwidth {bw}",
                n = self.n,
                bw = self.bw
            ),
        }
    }

    /// Entry `a_ij`; `0.0` outside the band. Panics if `i ≥ n` or `j ≥ n`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        assert!(
            i < self.n && j < self.n,
            "index ({i}, {j}) out of bounds for n = {}",
            self.n
        );
        self.index(i, j).map_or(0.0, |k| self.data[k])
    }

    /// `a_ij += v`. Panics if `(i, j)` is outside the matrix or the band (a programming error).
    pub fn add(&mut self, i: usize, j: usize, v: f64) {
        self.pairs.take();
        let k = self.index_or_panic(i, j);
        self.data[k] += v;
    }

    /// `a_ij = v`. Panics if `(i, j)` is outside the matrix or the band.
    pub fn set(&mut self, i: usize, j: usize, v: f64) {
        self.pairs.take();
        let k = self.index_or_panic(i, j);
        self.data[k] = v;
    }

    /// `a_{p+r, p+c} += block[r·m + c]` for `r, c < m`: adds a dense row-major `m×m` block
    /// at `(p, p)` (for example an element matrix).
    ///
    /// Panics unless `block.len() == m²`, `p + m ≤ n` and `m ≤ bw + 1` (so the block lies
    /// inside the band).
    pub fn add_block(&mut self, p: usize, m: usize, block: &[f64]) {
        self.pairs.take();
        assert_eq!(block.len(), m * m, "block must hold m² = {} entries", m * m);
        assert!(
            p + m <= self.n,
            "block {p}..{} exceeds n = {}",
            p + m,
            self.n
        );
        assert!(
            m <= self.bw + 1,
            "block size {m} exceeds bw + 1 = {}",
            self.bw + 1
        );
        let w = self.width();
        for r in 0..m {
            let i = p + r;
            // Column p lives at offset (p + bw − i) = bw − r in row i.
            let start = i * w + self.bw - r;
            let row = &mut self.data[start..start + m];
            for (a, &v) in row.iter_mut().zip(&block[r * m..(r + 1) * m]) {
                *a += v;
            }
        }
    }

    /// `self += alpha · other`. Panics unless both have the same `n` and `bw`.
    pub fn scaled_add(&mut self, alpha: f64, other: &BandMatrix) {
        self.pairs.take();
        assert!(
            self.n == other.n && self.bw == other.bw,
            "shape mismatch: ({}, bw {}) vs ({}, bw {})",
            self.n,
            self.bw,
            other.n,
            other.bw
        );
        for (a, &b) in self.data.iter_mut().zip(&other.data) {
            *a += alpha * b;
        }
    }

    /// Half-open column range `[lo, hi)` of the band in row `i`, and the storage index of
    /// `(i, lo)`.
    #[inline]
    fn row_range(&self, i: usize) -> (usize, usize, usize) {
        let lo = i.saturating_sub(self.bw);
        let hi = (i + self.bw + 1).min(self.n);
        (lo, hi, i * self.width() + lo + self.bw - i)
    }

    /// `y = A x`. Panics unless `x.len() == y.len() == n`.
    pub fn mul_vec(&self, x: &[f64], y: &mut [f64]) {
        y.fill(0.0);
        self.mul_vec_add(1.0, x, y);
    }

    /// `y += alpha · A x`. Panics unless `x.len() == y.len() == n`.
    pub fn mul_vec_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        assert_eq!(x.len(), self.n, "x must have length n");
        assert_eq!(y.len(), self.n, "y must have length n");
        match self.bw {
            // the bending system's band: interior rows as fixed-size dots (same order, same bits)
            3 => self.mul_vec_add_fixed::<7>(alpha, x, y),
            1 => self.mul_vec_add_fixed::<3>(alpha, x, y),
            _ => {
                for (i, yi) in y.iter_mut().enumerate() {
                    *yi += alpha * self.row_dot(i, x);
                }
            }
        }
    }

    /// Row `i` of `A` times `x`, over the row's band inside the matrix.
    #[inline]
    fn row_dot(&self, i: usize, x: &[f64]) -> f64 {
        let (lo, hi, s) = self.row_range(i);
        dot(&self.data[s..s + hi - lo], &x[lo..hi])
    }

    /// [`BandMatrix::mul_vec_add`] for a band of width `W = 2 bw + 1`: the rows whose band
    /// lies inside the matrix (`bw ≤ i < n − bw`) two at a time from the pair-interleaved copy
    /// (`pairs`): lane `l` of the pair sums `a_{i+l, k}·x_{i+l−bw+k}` over `k` in the same
    /// order as the general path (from the same neutral element as [`dot`]), so every row's
    /// result is bit-identical, and the two lanes form one vector operation each; the first and
    /// last `bw` rows (and an odd last interior row) take the general path.
    fn mul_vec_add_fixed<const W: usize>(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        debug_assert_eq!(W, 2 * bw + 1);
        let inner = if n >= W { bw..n - bw } else { n..n };
        let npairs = inner.len() / 2;
        let pairs = self.pairs.get_or_init(|| {
            let mut out = vec![0.0; npairs * 2 * W];
            for (q, chunk) in out.chunks_exact_mut(2 * W).enumerate() {
                let i = inner.start + 2 * q;
                for k in 0..W {
                    chunk[2 * k] = self.data[i * W + k];
                    chunk[2 * k + 1] = self.data[(i + 1) * W + k];
                }
            }
            out
        });
        let zero: f64 = std::iter::empty::<f64>().sum();
        let ys = y[inner.start..inner.start + 2 * npairs].chunks_exact_mut(2);
        let xs = x.windows(W + 1).step_by(2);
        for ((yp, a), xw) in ys.zip(pairs.chunks_exact(2 * W)).zip(xs) {
            // (an empty barrier: keeps the loop vectorizer from widening this loop across
            // pairs, which would gather every lane from two chunks; each pair is one vector)
            std::hint::black_box(());
            let (mut s0, mut s1) = (zero, zero);
            for k in 0..W {
                s0 += a[2 * k] * xw[k];
                s1 += a[2 * k + 1] * xw[k + 1];
            }
            yp[0] += alpha * s0;
            yp[1] += alpha * s1;
        }
        for i in (0..inner.start).chain(inner.start + 2 * npairs..n) {
            y[i] += alpha * self.row_dot(i, x);
        }
    }

    /// Imposes a homogeneous Dirichlet condition on DOF `k`: zeroes row `k` and column `k`
    /// and puts `1.0` on the diagonal. Panics if `k ≥ n`.
    pub fn constrain(&mut self, k: usize) {
        self.pairs.take();
        assert!(k < self.n, "DOF {k} out of bounds for n = {}", self.n);
        let lo = k.saturating_sub(self.bw);
        let hi = (k + self.bw + 1).min(self.n);
        for j in lo..hi {
            let a = self.index_or_panic(k, j);
            let b = self.index_or_panic(j, k);
            self.data[a] = 0.0;
            self.data[b] = 0.0;
        }
        let d = self.index_or_panic(k, k);
        self.data[d] = 1.0;
    }

    /// The matrix as a dense row-major `n×n` array (for tests and debugging).
    pub fn to_dense(&self) -> Vec<f64> {
        let n = self.n;
        let mut out = vec![0.0; n * n];
        for i in 0..n {
            let (lo, hi, s) = self.row_range(i);
            out[i * n + lo..i * n + hi].copy_from_slice(&self.data[s..s + hi - lo]);
        }
        out
    }
}

/// Error from [`TwistedFactor`] factorization or solve.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BandError {
    /// A pivot was zero, non-finite, or tiny relative to its row
    /// (`|pivot| < 1e-13 · max_j |a_row,j|`), so the matrix is (numerically) singular — or,
    /// since no pivoting is done in the band factorizations, needs pivoting.
    #[error("zero, tiny or non-finite pivot at row {row}")]
    Singular {
        /// Row (in the full matrix) where elimination broke down.
        row: usize,
    },
    /// The dense block `bw + 1` would exceed [`MAX_BLOCK`].
    #[error("half-bandwidth {bw} too large: block size bw + 1 must be at most {max}")]
    BandTooWide {
        /// Half-bandwidth of the matrix.
        bw: usize,
        /// [`MAX_BLOCK`].
        max: usize,
    },
    /// The matrix is smaller than one block (`n < bw + 1`).
    #[error("matrix of size {n} is smaller than the block size {block}")]
    TooSmall {
        /// Matrix size.
        n: usize,
        /// Block size `bw + 1`.
        block: usize,
    },
    /// The block position does not satisfy `p + block ≤ n`.
    #[error("block at {p} of size {block} does not fit in a matrix of size {n}")]
    BlockOutOfRange {
        /// Requested block position.
        p: usize,
        /// Block size `bw + 1`.
        block: usize,
        /// Matrix size.
        n: usize,
    },
}

/// Factorization of a constant band matrix `A0` enabling `O(n·bw)` solves of
/// `(A0 + E) x = b` for a dense `(bw+1)×(bw+1)` block `E` at rows/columns `p..p+bw+1`.
///
/// Holds the top-down factorization `A0 = L U`, the bottom-up factorization `A0 = Ũ L̃`
/// (both without pivoting, stored in band layout), and for every block position
/// `p ∈ [0, n − bw − 1]` the `bw×bw` Schur contributions `−L_BT U_TB` (on rows/columns
/// `p..p+bw`) and `−Ũ_BR L̃_RB` (on rows/columns `p+1..p+bw+1`), computed on the first
/// solve with a block; see the [module documentation](self). Memory is `O(n·bw²)`.
///
/// Because no pivoting is done, `A0` must admit both factorizations (true for symmetric
/// positive definite or diagonally dominant matrices, including identity rows of
/// constrained DOFs); `A0 + E` only needs its `m×m` Schur complement `S` to be
/// nonsingular, which is solved with partial pivoting.
#[derive(Clone, Debug)]
pub struct TwistedFactor {
    n: usize,
    bw: usize,
    /// Original `A0` (band layout), for `A0_BB`.
    a0: Vec<f64>,
    /// `L` strictly below the diagonal, `U` on and above (band layout).
    lu: Vec<f64>,
    /// `1 / u_ii`.
    inv_u: Vec<f64>,
    /// `Ũ` strictly above the diagonal, `L̃` on and below (band layout).
    ul: Vec<f64>,
    /// `1 / l̃_ii`.
    inv_l: Vec<f64>,
    /// The Schur contributions, computed on the first block solve: a factorization that only
    /// ever solves `A0 x = b` (the static deflection, the modal analysis's shift-and-invert)
    /// never pays for them.
    schur: OnceLock<Schur>,
}

/// The Schur contributions of [`TwistedFactor`] for every block position `p`.
#[derive(Clone, Debug)]
struct Schur {
    /// `top[p·bw² + r·bw + c] = −(L_BT U_TB)_{p+r, p+c}`.
    top: Vec<f64>,
    /// `bot[p·bw² + r·bw + c] = −(Ũ_BR L̃_RB)_{p+1+r, p+1+c}`.
    bot: Vec<f64>,
}

impl TwistedFactor {
    /// Factors `A0` from the top and from the bottom, cost `O(n·bw²)`; the Schur
    /// contributions for all block positions (`O(n·bw³)`) follow on the first solve with a
    /// block.
    ///
    /// # Errors
    /// [`BandError::BandTooWide`] if `bw + 1 > MAX_BLOCK`, [`BandError::TooSmall`] if
    /// `n < bw + 1` (no block fits), [`BandError::Singular`] if a pivot of either
    /// factorization is zero, non-finite or tiny relative to its row of `A0`.
    pub fn new(a0: &BandMatrix) -> Result<Self, BandError> {
        let (n, bw) = (a0.n, a0.bw);
        let m = bw + 1;
        if m > MAX_BLOCK {
            return Err(BandError::BandTooWide { bw, max: MAX_BLOCK });
        }
        if n < m {
            return Err(BandError::TooSmall { n, block: m });
        }
        let w = 2 * bw + 1;
        let row_scale: Vec<f64> = a0
            .data
            .chunks_exact(w)
            .map(|r| r.iter().fold(0.0_f64, |s, v| s.max(v.abs())))
            .collect();

        // Top-down: A0 = L U.
        let mut lu = a0.data.clone();
        let inv_u = band_lu_in_place(n, bw, &mut lu, |r| row_scale[r])
            .map_err(|r| BandError::Singular { row: r })?;

        // Bottom-up: the reversal J A0 J of a band matrix is the reversal of its band storage;
        // J A0 J = Lr Ur gives A0 = (J Lr J)(J Ur J) = Ũ L̃.
        let mut ul = a0.data.clone();
        ul.reverse();
        let mut inv_l = band_lu_in_place(n, bw, &mut ul, |r| row_scale[n - 1 - r])
            .map_err(|r| BandError::Singular { row: n - 1 - r })?;
        ul.reverse();
        inv_l.reverse();

        Ok(Self {
            n,
            bw,
            a0: a0.data.clone(),
            lu,
            inv_u,
            ul,
            inv_l,
            schur: OnceLock::new(),
        })
    }

    /// The Schur contributions for all block positions (computed once, on first use).
    fn schur(&self) -> &Schur {
        self.schur.get_or_init(|| {
            let (n, bw, lu, ul) = (self.n, self.bw, &self.lu, &self.ul);
            let (m, w) = (bw + 1, 2 * bw + 1);
            // Schur contributions for p = 0..=n−m.
            let np = n - m + 1;
            let bw2 = bw * bw;
            let mut top = vec![0.0; np * bw2];
            let mut bot = vec![0.0; np * bw2];
            let at = |f: &[f64], i: usize, j: usize| f[i * w + j + bw - i];
            for p in 0..np {
                for r in 0..bw {
                    for c in 0..bw {
                        // −Σ_{k<p} L(i,k) U(k,j), i = p+r, j = p+c; non-zero for k ≥ max(i,j) − bw.
                        let (i, j) = (p + r, p + c);
                        let k0 = (i.max(j)).saturating_sub(bw);
                        let s: f64 = (k0..p).map(|k| at(lu, i, k) * at(lu, k, j)).sum();
                        top[p * bw2 + r * bw + c] = -s;
                        // −Σ_{k≥p+m} Ũ(i,k) L̃(k,j), i = p+1+r, j = p+1+c; non-zero for k ≤ min(i,j) + bw.
                        let (i, j) = (p + 1 + r, p + 1 + c);
                        let k1 = (i.min(j) + bw + 1).min(n);
                        let s: f64 = (p + m..k1).map(|k| at(ul, i, k) * at(ul, k, j)).sum();
                        bot[p * bw2 + r * bw + c] = -s;
                    }
                }
            }
            Schur { top, bot }
        })
    }

    /// Matrix size `n`.
    pub fn n(&self) -> usize {
        self.n
    }

    /// Size `m = bw + 1` of the dense block `E` accepted by
    /// [`solve_with_block_in_place`](Self::solve_with_block_in_place).
    pub fn block_size(&self) -> usize {
        self.bw + 1
    }

    /// Solves `A0 x = b` in place (`b` is overwritten with `x`) using `A0 = L U`.
    /// Cost `O(n·bw)`. Panics unless `b.len() == n`.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        assert_eq!(b.len(), self.n, "b must have length n");
        self.sweep(Sweep::ForwardTop, self.n, b);
        self.sweep(Sweep::BackwardTop, self.n, b);
    }

    /// Solves `(A0 + E) x = b` in place (`b` is overwritten with `x`), where `E` is the dense
    /// row-major `m×m` block (`m = bw + 1`, `e.len() == m²`) added at rows/columns
    /// `p..p+m`, i.e. `(A0 + E)_{p+r, p+c} = a0_{p+r, p+c} + e[r·m + c]`.
    ///
    /// With `T = [0, p)`, `B = [p, p+m)`, `R = [p+m, n)`:
    ///
    /// 1. `y_T = L_TT⁻¹ b_T`, `b_B −= L_BT y_T`;  `y_R = Ũ_RR⁻¹ b_R`, `b_B −= Ũ_BR y_R`;
    /// 2. `S = A0_BB + E − L_BT U_TB − Ũ_BR L̃_RB`, `x_B = S⁻¹ b_B` (Gaussian elimination
    ///    with partial pivoting);
    /// 3. `x_T = U_TT⁻¹ (y_T − U_TB x_B)`, `x_R = L̃_RR⁻¹ (y_R − L̃_RB x_B)`.
    ///
    /// Cost `O(n·bw + bw³)`, no allocation.
    ///
    /// # Errors
    /// [`BandError::BlockOutOfRange`] if `p + m > n`; [`BandError::Singular`] if a pivot of
    /// `S` is zero, non-finite or below `1e-13` times the largest magnitude of the terms
    /// summed into its row of `S` (entries of `A0_BB`, `E` and the Schur contributions; `b` is
    /// then left partially transformed).
    ///
    /// # Panics
    /// If `e.len() != m²` or `b.len() != n`.
    pub fn solve_with_block_in_place(
        &self,
        p: usize,
        e: &[f64],
        b: &mut [f64],
    ) -> Result<(), BandError> {
        let mut red = self.reduce_onto_block(p, e, b)?;
        let m = red.m;
        dense_solve(m, &mut red.s, &mut red.rhs, &mut red.scale)
            .map_err(|k| BandError::Singular { row: p + k })?;
        b[p..p + m].copy_from_slice(&red.rhs[..m]);
        self.back_substitute_from_block(p, b);
        Ok(())
    }

    /// [`solve_with_block_in_place`](Self::solve_with_block_in_place), handing every unknown
    /// once, in no particular order, to `solved(i, &x[i..i + len])`: in groups of up to three
    /// as soon as the back substitution has computed them, where it runs one dependency chain
    /// (so that work on the solution, a time step's update of its state, overlaps the chain's
    /// latency instead of following in a pass of its own), and as two long runs after the
    /// substitution for the rows where it runs two chains at once and keeps the processor busy
    /// (a vectorized pass for the caller). `b` holds `x` afterwards as well. On an error,
    /// `solved` is not called.
    ///
    /// # Errors
    /// As [`solve_with_block_in_place`](Self::solve_with_block_in_place).
    pub fn solve_with_block_in_place_each(
        &self,
        p: usize,
        e: &[f64],
        b: &mut [f64],
        mut solved: impl FnMut(usize, &[f64]),
    ) -> Result<(), BandError> {
        let mut red = self.reduce_onto_block(p, e, b)?;
        let m = red.m;
        dense_solve(m, &mut red.s, &mut red.rhs, &mut red.scale)
            .map_err(|k| BandError::Singular { row: p + k })?;
        b[p..p + m].copy_from_slice(&red.rhs[..m]);
        if self.bw == 3 {
            self.backward_both_bw3(p, b, solved);
        } else {
            self.back_substitute_from_block(p, b);
            solved(0, b);
        }
        Ok(())
    }

    /// Steps 1 and 2 of [`solve_with_block_in_place`](Self::solve_with_block_in_place)
    /// without the solve: eliminates `T` and `R` from `b` (rows outside `B` become the
    /// intermediate `y_T`, `y_R`) and returns the `m×m` Schur complement `S` with the reduced
    /// right-hand side `b̃_B`, so that `x_B = S⁻¹ (b̃_B + g)` for any extra load `g` that lives
    /// on the block only. The caller solves the small system (possibly coupled to unknowns of
    /// its own), writes `x_B` into `b[p..p+m]` and calls
    /// [`back_substitute_from_block`](Self::back_substitute_from_block). Cost `O(n·bw)`.
    ///
    /// # Errors
    /// [`BandError::BlockOutOfRange`] if `p + m > n`.
    ///
    /// # Panics
    /// If `e.len() != m²` or `b.len() != n`.
    pub fn reduce_onto_block(
        &self,
        p: usize,
        e: &[f64],
        b: &mut [f64],
    ) -> Result<ReducedBlock, BandError> {
        let (n, bw) = (self.n, self.bw);
        let m = bw + 1;
        assert_eq!(e.len(), m * m, "e must hold m² = {} entries", m * m);
        assert_eq!(b.len(), n, "b must have length n");
        if p + m > n {
            return Err(BandError::BlockOutOfRange { p, block: m, n });
        }
        // 1. Eliminate T (top-down) and R (bottom-up) from the right-hand side.
        self.sweep(Sweep::ForwardBoth, p, b);
        Ok(self.schur_block(p, e, b))
    }

    /// Step 2 of [`reduce_onto_block`](Self::reduce_onto_block), after its sweep: the dense
    /// Schur complement `S` and the reduced right-hand side `b[p..p+m]`.
    fn schur_block(&self, p: usize, e: &[f64], b: &[f64]) -> ReducedBlock {
        // the bending system's half-bandwidth as a constant (the loops unroll; same operations)
        match self.bw {
            3 => self.schur_block_bw(3, p, e, b),
            bw => self.schur_block_bw(bw, p, e, b),
        }
    }

    #[inline(always)]
    fn schur_block_bw(&self, bw: usize, p: usize, e: &[f64], b: &[f64]) -> ReducedBlock {
        let m = bw + 1;
        let w = 2 * bw + 1;
        // 2. Assemble the dense Schur complement S.
        let mut s = [0.0_f64; MAX_BLOCK * MAX_BLOCK];
        let mut rhs = [0.0_f64; MAX_BLOCK];
        // Magnitude of the terms summed into each row of S, so that cancellation shows up as a
        // tiny pivot. Per row, not over the whole block: the rows of one block can differ by
        // many orders of magnitude (N/m against N·m/rad, and the unit rows of fixed DOFs).
        let mut scale = [0.0_f64; MAX_BLOCK];
        for r in 0..m {
            let i = p + r;
            // Column p lives at offset bw − r in row i of the band.
            let a = &self.a0[i * w + bw - r..i * w + bw - r + m];
            let srow = &mut s[r * MAX_BLOCK..r * MAX_BLOCK + m];
            for ((sv, &av), &ev) in srow.iter_mut().zip(a).zip(&e[r * m..(r + 1) * m]) {
                *sv = av + ev;
                scale[r] = scale[r].max(av.abs()).max(ev.abs());
            }
            rhs[r] = b[i];
        }
        let bw2 = bw * bw;
        let schur = self.schur();
        let top = &schur.top[p * bw2..(p + 1) * bw2];
        let bot = &schur.bot[p * bw2..(p + 1) * bw2];
        for r in 0..bw {
            let t = &top[r * bw..(r + 1) * bw];
            let u = &bot[r * bw..(r + 1) * bw];
            for c in 0..bw {
                s[r * MAX_BLOCK + c] += t[c];
                s[(r + 1) * MAX_BLOCK + c + 1] += u[c];
                scale[r] = scale[r].max(t[c].abs());
                scale[r + 1] = scale[r + 1].max(u[c].abs());
            }
        }
        ReducedBlock {
            p,
            m,
            s,
            rhs,
            scale,
        }
    }

    /// Step 3 of [`solve_with_block_in_place`](Self::solve_with_block_in_place): with `x_B`
    /// in `b[p..p+m]` and the rest of `b` as [`reduce_onto_block`](Self::reduce_onto_block)
    /// left it, back-substitutes through `T` (upwards) and `R` (downwards), so that `b` holds
    /// the whole solution `x`. Cost `O(n·bw)`.
    pub fn back_substitute_from_block(&self, p: usize, b: &mut [f64]) {
        self.sweep(Sweep::BackwardBoth, p, b);
    }

    /// Solves `(A0 + Σ_k E_k) x = b` in place for several dense `m×m` blocks `E_k` at
    /// rows/columns `p_k..p_k+m` (`blocks[k] = (p_k, e_k)`, row-major as in
    /// [`solve_with_block_in_place`](Self::solve_with_block_in_place)): several loads on the
    /// beam at once.
    ///
    /// No block: `A0 x = b`. One block: exactly
    /// [`solve_with_block_in_place`](Self::solve_with_block_in_place). More: with
    /// `A1 = A0 + E_1` (solved by the twisted factorization) and the other blocks gathered on
    /// the union D of their rows/columns as `P E_D Pᵀ` (r = |D| ≤ 7·m), the
    /// Sherman–Morrison–Woodbury identity
    ///
    /// ```text
    /// Z = A1⁻¹ P,  u = A1⁻¹ b,  (I + E_D Z_D) y = E_D u_D,  x = u − Z y
    /// ```
    ///
    /// (Golub & Van Loan, *Matrix Computations*, §2.1.4): r + 1 solves with `A1` and one dense
    /// r×r solve, so the cost stays `O(n·bw·r)`, linear in n. Blocks at the same position
    /// should be summed by the caller (they would only enlarge nothing, but cost a solve).
    /// `work` is scratch space reused between calls.
    ///
    /// # Errors
    /// As [`solve_with_block_in_place`](Self::solve_with_block_in_place); [`BandError::Singular`]
    /// (at the row of D) if the capacitance matrix `I + E_D Z_D` is numerically singular.
    ///
    /// # Panics
    /// If a block does not hold m² entries, `b.len() != n`, or more than 8 blocks are given.
    pub fn solve_with_blocks_in_place(
        &self,
        blocks: &[(usize, &[f64])],
        b: &mut [f64],
        work: &mut BlocksWork,
    ) -> Result<(), BandError> {
        let (n, m) = (self.n, self.bw + 1);
        let (&(p1, e1), rest) = match blocks {
            [] => {
                self.solve_in_place(b);
                return Ok(());
            }
            [(p, e)] => return self.solve_with_block_in_place(*p, e, b),
            [first, rest @ ..] => (first, rest),
        };
        assert!(blocks.len() <= MAX_BLOCK, "at most {MAX_BLOCK} blocks");
        let w = work;
        w.dofs.clear();
        for &(p, e) in rest {
            assert_eq!(e.len(), m * m, "e must hold m² = {} entries", m * m);
            if p + m > n {
                return Err(BandError::BlockOutOfRange { p, block: m, n });
            }
            w.dofs.extend(p..p + m);
        }
        w.dofs.sort_unstable();
        w.dofs.dedup();
        let r = w.dofs.len();
        let at = |dofs: &[usize], i: usize| dofs.binary_search(&i).expect("in D");
        w.e.clear();
        w.e.resize(r * r, 0.0);
        for &(p, e) in rest {
            for i in 0..m {
                let ri = at(&w.dofs, p + i);
                for j in 0..m {
                    w.e[ri * r + at(&w.dofs, p + j)] += e[i * m + j];
                }
            }
        }
        w.z.clear();
        w.z.resize(n * r, 0.0);
        for (j, col) in w.z.chunks_exact_mut(n).enumerate() {
            col[w.dofs[j]] = 1.0;
            self.solve_with_block_in_place(p1, e1, col)?;
        }
        self.solve_with_block_in_place(p1, e1, b)?;
        w.cap.clear();
        w.cap.resize(r * r, 0.0);
        w.y.clear();
        w.y.resize(r, 0.0);
        for i in 0..r {
            for k in 0..r {
                let eik = w.e[i * r + k];
                if eik != 0.0 {
                    let dk = w.dofs[k];
                    for j in 0..r {
                        w.cap[i * r + j] += eik * w.z[j * n + dk];
                    }
                    w.y[i] += eik * b[dk];
                }
            }
            w.cap[i * r + i] += 1.0;
        }
        dense_solve_general(r, &mut w.cap, &mut w.y)
            .map_err(|k| BandError::Singular { row: w.dofs[k] })?;
        for (j, col) in w.z.chunks_exact(n).enumerate() {
            let yj = w.y[j];
            for (bi, zi) in b.iter_mut().zip(col) {
                *bi -= zi * yj;
            }
        }
        Ok(())
    }

    /// Runs one of the substitutions of [`Sweep`] on `b`, with the fixed-length rows of the
    /// band's half-bandwidth where it has them (3 for the bending system, 1).
    fn sweep(&self, which: Sweep, q: usize, b: &mut [f64]) {
        match self.bw {
            3 => self.sweep_fixed::<3>(which, q, b),
            1 => self.sweep_fixed::<1>(which, q, b),
            _ => self.sweep_fixed::<0>(which, q, b),
        }
    }

    fn sweep_fixed<const BW: usize>(&self, which: Sweep, q: usize, b: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        match which {
            Sweep::ForwardTop => {
                for i in 0..(q + bw).min(n) {
                    self.forward_top_row::<BW>(q, i, b);
                }
            }
            Sweep::BackwardTop => {
                for i in (0..q).rev() {
                    self.backward_top_row::<BW>(i, b);
                }
            }
            Sweep::ForwardBoth if BW == 3 && bw == 3 => self.forward_both_bw3(q, b),
            Sweep::ForwardBoth => {
                let (p, r) = (q, q + bw + 1);
                in_turn(
                    b,
                    (0..p, |i, b: &mut [f64]| self.forward_top_row::<BW>(p, i, b)),
                    ((r..n).rev(), |i, b: &mut [f64]| {
                        self.forward_bottom_row::<BW>(r, i, b)
                    }),
                );
                for i in p..p + bw {
                    self.forward_top_row::<BW>(p, i, b);
                }
                for i in (p + 1..r).rev() {
                    self.forward_bottom_row::<BW>(r, i, b);
                }
            }
            Sweep::BackwardBoth if BW == 3 && bw == 3 => {
                self.backward_both_bw3(q, b, |_, _: &[f64]| {})
            }
            Sweep::BackwardBoth => in_turn(
                b,
                ((0..q).rev(), |i, b: &mut [f64]| {
                    self.backward_top_row::<BW>(i, b)
                }),
                (q + bw + 1..n, |i, b: &mut [f64]| {
                    self.backward_bottom_row::<BW>(i, b)
                }),
            ),
        }
    }

    /// [`Sweep::ForwardBoth`] at `p` for the bending system's half-bandwidth 3: the rows
    /// whose band lies inside `T` (`3 ≤ i < p`) and inside `R` (`r ≤ i < n − 3`) three at a
    /// time ([`rows3`]: the last three unknowns of each recurrence kept in locals, no reload of
    /// `b`, which a store forwarded into a wider load would stall, and no index arithmetic,
    /// bounds checks or register moves per row), a group of each recurrence in turn while both
    /// have one, so that the processor overlaps the two dependency chains; the other rows by
    /// the per-row functions. Every row sees the same operations in the same order as in the
    /// per-row path, so the result is bit-identical.
    fn forward_both_bw3(&self, p: usize, b: &mut [f64]) {
        const BW: usize = 3;
        const W: usize = 2 * BW + 1;
        let n = self.n;
        let r = p + BW + 1;
        debug_assert!(self.bw == BW && r <= n);
        // The first rows of T and the last of R (bands cut by the matrix's edge).
        let top_lo = BW.min(p);
        for i in 0..top_lo {
            self.forward_top_row::<BW>(p, i, b);
        }
        let bot_hi = (n - BW).max(r);
        for i in (bot_hi..n).rev() {
            self.forward_bottom_row::<BW>(r, i, b);
        }
        {
            // [x_{i−3}, x_{i−2}, x_{i−1}] of the top recurrence, [x_{i+3}, x_{i+2}, x_{i+1}]
            // of the bottom one: oldest first (read only where a fast row follows).
            let mut ts = if p > BW { [b[0], b[1], b[2]] } else { [0.0; 3] };
            let mut us = if bot_hi + BW <= n && bot_hi > r {
                [b[bot_hi + 2], b[bot_hi + 1], b[bot_hi]]
            } else {
                [0.0; 3]
            };
            let (bt, rest) = b.split_at_mut(p);
            let bt = &mut bt[top_lo..];
            let br = &mut rest[r - p..bot_hi - p];
            let lt = &self.lu[top_lo * W..p * W];
            let lb = &self.ul[r * W..bot_hi * W];
            // T upwards in groups from its first row, R downwards from its last: the rows
            // left over (fewer than three) come last in each direction.
            let (bt, bt_rest) = bt.split_at_mut(bt.len() / 3 * 3);
            let (lt, lt_rest) = lt.split_at(bt.len() * W);
            let (br_rest, br) = br.split_at_mut(br.len() % 3);
            let (lb_rest, lb) = lb.split_at(br_rest.len() * W);
            let k = (bt.len() / 3).min(br.len() / 3);
            let mut top = bt.chunks_exact_mut(3).zip(lt.chunks_exact(3 * W));
            let mut bot = br.rchunks_exact_mut(3).zip(lb.rchunks_exact(3 * W));
            for ((bi, l), (bj, u)) in top.by_ref().take(k).zip(bot.by_ref().take(k)) {
                rows3::<true, false>(bi, l, &[], &mut ts, 0, &mut |_, _: &[f64]| {});
                rows3::<false, false>(bj, u, &[], &mut us, 0, &mut |_, _: &[f64]| {});
            }
            for (bi, l) in top {
                rows3::<true, false>(bi, l, &[], &mut ts, 0, &mut |_, _: &[f64]| {});
            }
            for (bj, u) in bot {
                rows3::<false, false>(bj, u, &[], &mut us, 0, &mut |_, _: &[f64]| {});
            }
            for (bi, l) in bt_rest.iter_mut().zip(lt_rest.chunks_exact(W)) {
                *bi = row3::<true>(*bi, l, &mut ts);
            }
            for (bj, u) in br_rest.iter_mut().rev().zip(lb_rest.chunks_exact(W).rev()) {
                *bj = row3::<false>(*bj, u, &mut us);
            }
        }
        // The rows of B: the top sweep's updates first.
        for i in p..p + BW {
            self.forward_top_row::<BW>(p, i, b);
        }
        for i in (p + 1..r).rev() {
            self.forward_bottom_row::<BW>(r, i, b);
        }
    }

    /// [`Sweep::BackwardBoth`] at `p` for half-bandwidth 3, with `x_B` in `b[p..p + 4]`: the
    /// back substitutions with `U` (rows `p − 1` down to `0`) and `L̃` (rows `r..n`) in groups
    /// of three as in [`forward_both_bw3`](Self::forward_both_bw3); every row's band lies
    /// inside the matrix (`i + 3 < p + 4 ≤ n` above, `i ≥ r > 3` below). Same bits as the
    /// per-row path.
    fn backward_both_bw3(&self, p: usize, b: &mut [f64], mut solved: impl FnMut(usize, &[f64])) {
        const BW: usize = 3;
        const W: usize = 2 * BW + 1;
        let n = self.n;
        let r = p + BW + 1;
        debug_assert!(self.bw == BW && r <= n);
        solved(p, &b[p..r]);
        // [x_{i+3}, x_{i+2}, x_{i+1}] above, [x_{i−3}, x_{i−2}, x_{i−1}] below: oldest first
        let mut us = [b[p + 2], b[p + 1], b[p]];
        let mut ts = [b[r - 3], b[r - 2], b[r - 1]];
        let (bt, rest) = b.split_at_mut(p);
        let br = &mut rest[r - p..];
        let (ut, iut) = (&self.lu[..p * W], &self.inv_u[..p]);
        let (lb, ilb) = (&self.ul[r * W..n * W], &self.inv_l[r..n]);
        // T downwards from its last row, R upwards from its first, in groups of three; the
        // rows left over come last in each direction.
        let (bt_rest, bt) = bt.split_at_mut(bt.len() % 3);
        let (ut_rest, ut) = ut.split_at(bt_rest.len() * W);
        let (iut_rest, iut) = iut.split_at(bt_rest.len());
        let (br, br_rest) = br.split_at_mut(br.len() / 3 * 3);
        let (lb, lb_rest) = lb.split_at(br.len() * W);
        let (ilb, ilb_rest) = ilb.split_at(br.len());
        let k = (bt.len() / 3).min(br.len() / 3);
        // the first row of each group (in storage order) and its step
        let (mut it, mut ib) = (p, r);
        let mut top = bt
            .rchunks_exact_mut(3)
            .zip(ut.rchunks_exact(3 * W))
            .zip(iut.rchunks_exact(3));
        let mut bot = br
            .chunks_exact_mut(3)
            .zip(lb.chunks_exact(3 * W))
            .zip(ilb.chunks_exact(3));
        // (the rows of this loop go to `solved` afterwards, as two runs: the two chains keep
        // the processor busy, so work on each group would only add to them)
        for (((bi, u), iu), ((bj, l), il)) in top.by_ref().take(k).zip(bot.by_ref().take(k)) {
            rows3::<false, true>(bi, u, iu, &mut us, 0, &mut |_, _: &[f64]| {});
            rows3::<true, true>(bj, l, il, &mut ts, 0, &mut |_, _: &[f64]| {});
        }
        it -= 3 * k;
        ib += 3 * k;
        for ((bi, u), iu) in top {
            it -= 3;
            rows3::<false, true>(bi, u, iu, &mut us, it, &mut solved);
        }
        for ((bj, l), il) in bot {
            rows3::<true, true>(bj, l, il, &mut ts, ib, &mut solved);
            ib += 3;
        }
        let top_rest = bt_rest
            .iter_mut()
            .zip(ut_rest.chunks_exact(W))
            .zip(iut_rest);
        for (i, ((bi, u), &iu)) in top_rest.enumerate().rev() {
            *bi = row3::<false>(*bi, u, &mut us) * iu;
            us[2] = *bi;
            solved(i, std::slice::from_ref(bi));
        }
        let bot_rest = br_rest
            .iter_mut()
            .zip(lb_rest.chunks_exact(W))
            .zip(ilb_rest);
        for (i, ((bj, l), &il)) in bot_rest.enumerate() {
            *bj = row3::<true>(*bj, l, &mut ts) * il;
            ts[2] = *bj;
            solved(ib + i, std::slice::from_ref(bj));
        }
        solved(p - 3 * k, &b[p - 3 * k..p]);
        solved(r, &b[r..r + 3 * k]);
    }

    /// Row `i` of [`Sweep::ForwardTop`] (columns `< q`). With `BW == bw` a row
    /// whose band lies inside `0..q` takes a fixed-length dot in the same order (same bits,
    /// no loop over a run-time length); every other row (or every row, `BW ≠ bw`) the
    /// general one. So for the three other rows below.
    #[inline(always)]
    fn forward_top_row<const BW: usize>(&self, q: usize, i: usize, b: &mut [f64]) {
        let bw = self.bw;
        let w = 2 * bw + 1;
        if BW == bw && i >= BW && i < q {
            let l: &[f64; BW] = self.lu[i * w..i * w + BW].try_into().expect("BW");
            let x: &[f64; BW] = b[i - BW..i].try_into().expect("BW");
            b[i] = sub_dot(b[i], l, x);
            return;
        }
        let lo = i.saturating_sub(bw);
        let hi = i.min(q);
        if lo < hi {
            let s0 = i * w + lo + bw - i;
            b[i] = sub_dot(b[i], &self.lu[s0..s0 + hi - lo], &b[lo..hi]);
        }
    }

    /// Row `i` of [`Sweep::BackwardTop`].
    #[inline]
    fn backward_top_row<const BW: usize>(&self, i: usize, b: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        let s0 = i * (2 * bw + 1) + bw + 1;
        let acc = if BW == bw && i + BW < n {
            let u: &[f64; BW] = self.lu[s0..s0 + BW].try_into().expect("BW");
            let x: &[f64; BW] = b[i + 1..i + 1 + BW].try_into().expect("BW");
            sub_dot_rev(b[i], u, x)
        } else {
            let hi = (i + bw + 1).min(n);
            sub_dot_rev(b[i], &self.lu[s0..s0 + hi - i - 1], &b[i + 1..hi])
        };
        b[i] = acc * self.inv_u[i];
    }

    /// Row `i` of the bottom-up forward substitution over columns `≥ q`
    /// ([`Sweep::ForwardBoth`]).
    #[inline(always)]
    fn forward_bottom_row<const BW: usize>(&self, q: usize, i: usize, b: &mut [f64]) {
        let (n, bw) = (self.n, self.bw);
        let w = 2 * bw + 1;
        if BW == bw && i + 1 >= q && i + BW < n {
            let s0 = i * w + bw + 1;
            let u: &[f64; BW] = self.ul[s0..s0 + BW].try_into().expect("BW");
            let x: &[f64; BW] = b[i + 1..i + 1 + BW].try_into().expect("BW");
            b[i] = sub_dot_rev(b[i], u, x);
            return;
        }
        let lo = (i + 1).max(q);
        let hi = (i + bw + 1).min(n);
        if lo < hi {
            let s0 = i * w + lo + bw - i;
            b[i] = sub_dot_rev(b[i], &self.ul[s0..s0 + hi - lo], &b[lo..hi]);
        }
    }

    /// Row `i` of the back substitution with `L̃` ([`Sweep::BackwardBoth`]).
    #[inline]
    fn backward_bottom_row<const BW: usize>(&self, i: usize, b: &mut [f64]) {
        let bw = self.bw;
        let w = 2 * bw + 1;
        let acc = if BW == bw && i >= BW {
            let l: &[f64; BW] = self.ul[i * w..i * w + BW].try_into().expect("BW");
            let x: &[f64; BW] = b[i - BW..i].try_into().expect("BW");
            sub_dot(b[i], l, x)
        } else {
            let lo = i.saturating_sub(bw);
            let s0 = i * w + lo + bw - i;
            sub_dot(b[i], &self.ul[s0..s0 + i - lo], &b[lo..i])
        };
        b[i] = acc * self.inv_l[i];
    }
}

/// The substitutions of [`TwistedFactor`]'s solves, each over the rows it names (`q` as
/// [`TwistedFactor::sweep`] takes it).
#[derive(Clone, Copy, Debug)]
enum Sweep {
    /// Forward substitution with `L` over columns `0..q`: rows `0..q` become
    /// `y = L_{[0,q)}⁻¹ b`, and rows `q..q+bw` get `b_i −= Σ_{k<q} l_ik y_k`.
    ForwardTop,
    /// Back substitution with `U` over rows `q−1` down to `0`, using the already known
    /// `x_j` for `j ≥ q`: `x_i = (y_i − Σ_{j>i} u_ij x_j) / u_ii`.
    BackwardTop,
    /// Step 1 of the block solve at `p = q`: `ForwardTop` over `0..p` and the bottom-up
    /// forward substitution with `Ũ` over columns `n−1` down to `r = p + bw + 1` (rows `r..n`
    /// become `y = Ũ_{[r,n)}⁻¹ b`, rows `r−bw..r` get `b_i −= Σ_{k≥r} ũ_ik y_k`). The two
    /// recurrences are independent on `T` and `R`, so their rows are taken in turn
    /// ([`in_turn`]): the processor overlaps the two dependency chains. Every row sees the same
    /// operations in the same order as one sweep after the other (the rows of `B` that both
    /// update, the top sweep's first), so the result is bit-identical.
    ForwardBoth,
    /// Step 3 of the block solve at `p = q`: back substitution with `U` over rows `p−1` down
    /// to `0` and with `L̃` over rows `r..n` (`x_i = (y_i − Σ_{j<i} l̃_ij x_j) / l̃_ii`), both
    /// from the known `x_B`; independent, so taken in turn as in `ForwardBoth` (same bits).
    BackwardBoth,
}

/// Runs two independent row recurrences on `b` in turn, one row of each (then the rest of the
/// longer): `first.1(i, b)` for the rows `i` of `first.0`, `second.1` for those of `second.0`.
/// Each recurrence sees its rows in its own order, so the result is that of one after the
/// other when they touch disjoint rows, and the processor overlaps the two dependency chains.
#[inline]
fn in_turn<A, B, F, G>(b: &mut [f64], first: (A, F), second: (B, G))
where
    A: Iterator<Item = usize>,
    B: Iterator<Item = usize>,
    F: Fn(usize, &mut [f64]),
    G: Fn(usize, &mut [f64]),
{
    let ((mut rows_a, f), (mut rows_b, g)) = (first, second);
    loop {
        let (i, j) = (rows_a.next(), rows_b.next());
        if i.is_none() && j.is_none() {
            return;
        }
        if let Some(i) = i {
            f(i, b);
        }
        if let Some(j) = j {
            g(j, b);
        }
    }
}

/// One row of a half-bandwidth-3 substitution with the last three unknowns `x = [oldest, …,
/// newest]` of its direction: `((b − c₀x₀) − c₁x₁) − c₂x₂` with `c = (a₀, a₁, a₂)` of the band
/// row `a` for a recurrence upwards in the rows (`UP`, the columns left of the diagonal) and
/// `c = (a₆, a₅, a₄)` downwards; `x` then shifts in the result. That is [`sub_dot`] over
/// `a[0..3]` against `[x_{i−3}, x_{i−2}, x_{i−1}]` and [`sub_dot_rev`] over `a[4..7]` against
/// `[x_{i+1}, x_{i+2}, x_{i+3}]`, term by term.
#[inline(always)]
fn row3<const UP: bool>(b: f64, a: &[f64], x: &mut [f64; 3]) -> f64 {
    let v = if UP {
        b - a[0] * x[0] - a[1] * x[1] - a[2] * x[2]
    } else {
        b - a[6] * x[0] - a[5] * x[1] - a[4] * x[2]
    };
    *x = [x[1], x[2], v];
    v
}

/// Three consecutive rows of a half-bandwidth-3 substitution ([`row3`]): `b` the three
/// unknowns in storage order, `a` their band rows (`3·7` entries); upwards (`UP`) the rows are
/// taken in storage order, downwards from the last. With `INV` each row's result is scaled by
/// its `inv` entry (a back substitution's `1/u_ii` or `1/l̃_ii`) before it is stored and
/// shifted in; `solved(first, &b)` then receives the three results (`first` the group's
/// first row in storage order).
#[inline(always)]
fn rows3<const UP: bool, const INV: bool>(
    b: &mut [f64],
    a: &[f64],
    inv: &[f64],
    x: &mut [f64; 3],
    first: usize,
    solved: &mut impl FnMut(usize, &[f64]),
) {
    const W: usize = 7;
    let (b, a): (&mut [f64; 3], &[f64; 3 * W]) = (
        b.try_into().expect("three rows"),
        a.try_into().expect("three band rows"),
    );
    let inv: [f64; 3] = if INV {
        inv.try_into().expect("three pivots")
    } else {
        [1.0; 3]
    };
    for t in 0..3 {
        let k = if UP { t } else { 2 - t };
        let row = &a[k * W..(k + 1) * W];
        let mut v = row3::<UP>(b[k], row, x);
        if INV {
            v *= inv[k];
            x[2] = v;
        }
        b[k] = v;
    }
    solved(first, &b[..]);
}

/// `acc − Σ a_k b_k`, summed in increasing `k` (so the last entry of `b`, typically the most
/// recently computed unknown, enters last and the dependency chain per row stays short).
#[inline]
fn sub_dot(acc: f64, a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(acc, |s, (x, y)| s - x * y)
}

/// `acc − Σ a_k b_k`, summed in decreasing `k` (the first entry of `b` enters last).
#[inline]
fn sub_dot_rev(acc: f64, a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).rev().fold(acc, |s, (x, y)| s - x * y)
}

#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// `true` if `pivot` is unusable relative to `scale`.
#[inline]
fn bad_pivot(pivot: f64, scale: f64) -> bool {
    !pivot.is_finite() || !scale.is_finite() || pivot == 0.0 || pivot.abs() < PIVOT_RTOL * scale
}

/// In-place band LU without pivoting of the `n×n` matrix with half-bandwidth `bw` in band
/// layout: afterwards `L` (unit diagonal implied) is strictly below the diagonal and `U` on and
/// above. Returns `1/u_ii`, or the row of the first bad pivot (judged against `row_scale`).
fn band_lu_in_place(
    n: usize,
    bw: usize,
    a: &mut [f64],
    row_scale: impl Fn(usize) -> f64,
) -> Result<Vec<f64>, usize> {
    let w = 2 * bw + 1;
    let mut inv = vec![0.0; n];
    for k in 0..n {
        let piv = a[k * w + bw];
        if bad_pivot(piv, row_scale(k)) {
            return Err(k);
        }
        let ip = 1.0 / piv;
        inv[k] = ip;
        let hi = (k + bw + 1).min(n);
        let (head, tail) = a.split_at_mut((k + 1) * w);
        // U row k, columns k+1..hi.
        let urow = &head[k * w + bw + 1..k * w + bw + hi - k];
        for i in k + 1..hi {
            let ri = &mut tail[(i - k - 1) * w..(i - k) * w];
            let off = k + bw - i; // offset of column k in row i
            let l = ri[off] * ip;
            ri[off] = l;
            for (x, &u) in ri[off + 1..off + hi - k].iter_mut().zip(urow) {
                *x -= l * u;
            }
        }
    }
    Ok(inv)
}

/// The `m×m` system left on the block `B = [p, p+m)` by
/// [`TwistedFactor::reduce_onto_block`]: the Schur complement `S` and the reduced right-hand
/// side `b̃_B`, so that `x_B = S⁻¹ (b̃_B + g)` for a load `g` on the block.
#[derive(Clone, Copy, Debug)]
pub struct ReducedBlock {
    p: usize,
    m: usize,
    s: [f64; MAX_BLOCK * MAX_BLOCK],
    rhs: [f64; MAX_BLOCK],
    scale: [f64; MAX_BLOCK],
}

impl ReducedBlock {
    /// The block size m.
    pub fn size(&self) -> usize {
        self.m
    }

    /// The reduced right-hand side `b̃_B` (m entries).
    pub fn rhs(&self) -> &[f64] {
        &self.rhs[..self.m]
    }

    /// `S⁻¹ r` for an `m`-vector `r` (Gaussian elimination with partial pivoting on a copy of
    /// `S`, so the block can be solved for several right-hand sides).
    ///
    /// # Errors
    /// [`BandError::Singular`] as [`TwistedFactor::solve_with_block_in_place`].
    ///
    /// # Panics
    /// If `r.len() != m`.
    pub fn solve(&self, r: &[f64]) -> Result<[f64; MAX_BLOCK], BandError> {
        assert_eq!(r.len(), self.m, "r must have length m");
        let (mut s, mut scale) = (self.s, self.scale);
        let mut x = [0.0; MAX_BLOCK];
        x[..self.m].copy_from_slice(r);
        dense_solve(self.m, &mut s, &mut x, &mut scale)
            .map_err(|k| BandError::Singular { row: self.p + k })?;
        Ok(x)
    }
}

/// Scratch space of [`TwistedFactor::solve_with_blocks_in_place`], reused between solves so
/// that a step allocates nothing once it has grown.
#[derive(Clone, Debug, Default)]
pub struct BlocksWork {
    dofs: Vec<usize>,
    e: Vec<f64>,
    z: Vec<f64>,
    cap: Vec<f64>,
    y: Vec<f64>,
}

/// Solves the dense row-major r×r system `a x = b` in place by Gaussian elimination with
/// partial pivoting; `Err(k)` if pivot k is non-finite or below [`PIVOT_RTOL`] times the
/// largest entry of its row.
fn dense_solve_general(r: usize, a: &mut [f64], b: &mut [f64]) -> Result<(), usize> {
    let scale: Vec<f64> = (0..r)
        .map(|i| {
            a[i * r..(i + 1) * r]
                .iter()
                .fold(0.0_f64, |s, v| s.max(v.abs()))
        })
        .collect();
    let mut perm: Vec<usize> = (0..r).collect();
    for k in 0..r {
        let piv = (k..r)
            .max_by(|&i, &j| a[i * r + k].abs().total_cmp(&a[j * r + k].abs()))
            .expect("k < r");
        if piv != k {
            for c in 0..r {
                a.swap(k * r + c, piv * r + c);
            }
            b.swap(k, piv);
            perm.swap(k, piv);
        }
        let d = a[k * r + k];
        if !d.is_finite() || d.abs() <= PIVOT_RTOL * scale[perm[k]] {
            return Err(perm[k]);
        }
        for i in k + 1..r {
            let f = a[i * r + k] / d;
            if f != 0.0 {
                for c in k..r {
                    a[i * r + c] -= f * a[k * r + c];
                }
                b[i] -= f * b[k];
            }
        }
    }
    for k in (0..r).rev() {
        let mut acc = b[k];
        for c in k + 1..r {
            acc -= a[k * r + c] * b[c];
        }
        b[k] = acc / a[k * r + k];
    }
    Ok(())
}

/// Solves the dense `m×m` system stored row-major with row stride [`MAX_BLOCK`] in `s`, right
/// side `x` (overwritten with the solution), by Gaussian elimination with partial pivoting.
/// Returns the elimination step of the first bad pivot (judged against `scale[k]`, the magnitude
/// of the terms that were summed into the pivot's row of `s`; rows and scales swap together).
fn dense_solve(
    m: usize,
    s: &mut [f64; MAX_BLOCK * MAX_BLOCK],
    x: &mut [f64; MAX_BLOCK],
    scale: &mut [f64; MAX_BLOCK],
) -> Result<(), usize> {
    // the bending block's size as a constant (the loops unroll; same operations)
    match m {
        4 => dense_solve_m(4, s, x, scale),
        m => dense_solve_m(m, s, x, scale),
    }
}

#[inline(always)]
fn dense_solve_m(
    m: usize,
    s: &mut [f64; MAX_BLOCK * MAX_BLOCK],
    x: &mut [f64; MAX_BLOCK],
    scale: &mut [f64; MAX_BLOCK],
) -> Result<(), usize> {
    const W: usize = MAX_BLOCK;
    for k in 0..m {
        let mut piv_row = k;
        let mut best = s[k * W + k].abs();
        for r in k + 1..m {
            let v = s[r * W + k].abs();
            if v > best {
                best = v;
                piv_row = r;
            }
        }
        if piv_row != k {
            for c in 0..m {
                s.swap(k * W + c, piv_row * W + c);
            }
            x.swap(k, piv_row);
            scale.swap(k, piv_row);
        }
        let piv = s[k * W + k];
        if bad_pivot(piv, scale[k]) {
            return Err(k);
        }
        let ip = 1.0 / piv;
        for r in k + 1..m {
            let l = s[r * W + k] * ip;
            if l != 0.0 {
                for c in k + 1..m {
                    s[r * W + c] -= l * s[k * W + c];
                }
                x[r] -= l * x[k];
            }
        }
    }
    for k in (0..m).rev() {
        let mut v = x[k];
        for c in k + 1..m {
            v -= s[k * W + c] * x[c];
        }
        x[k] = v / s[k * W + k];
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::prelude::*;
    use proptest::prelude::*;

    /// xorshift64* PRNG.
    struct Rng(u64);
    impl Rng {
        fn new(seed: u64) -> Self {
            Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
        }
        fn next_u64(&mut self) -> u64 {
            let mut x = self.0;
            x ^= x >> 12;
            x ^= x << 25;
            x ^= x >> 27;
            self.0 = x;
            x.wrapping_mul(0x2545_F491_4F6C_DD1D)
        }
        /// Uniform in [-1, 1).
        fn sym(&mut self) -> f64 {
            (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
        fn vec(&mut self, n: usize) -> Vec<f64> {
            (0..n).map(|_| self.sym()).collect()
        }
    }

    /// Symmetric, strictly diagonally dominant band matrix (hence SPD).
    fn random_dd_spd(n: usize, bw: usize, rng: &mut Rng) -> BandMatrix {
        let mut a = BandMatrix::zeros(n, bw);
        for i in 0..n {
            for j in i + 1..(i + bw + 1).min(n) {
                let v = rng.sym();
                a.set(i, j, v);
                a.set(j, i, v);
            }
        }
        for i in 0..n {
            let off: f64 = (0..n).filter(|&j| j != i).map(|j| a.get(i, j).abs()).sum();
            a.set(i, i, off + 0.5 + rng.sym().abs());
        }
        a
    }

    /// `B Bᵀ` with `B` lower triangular of lower bandwidth `bw`: SPD, not diagonally dominant.
    fn random_bbt(n: usize, bw: usize, rng: &mut Rng) -> BandMatrix {
        let mut bm = vec![0.0; n * n];
        for i in 0..n {
            bm[i * n + i] = 1.5 + rng.sym().abs();
            for j in i.saturating_sub(bw)..i {
                bm[i * n + j] = 0.5 * rng.sym();
            }
        }
        let mut a = BandMatrix::zeros(n, bw);
        for i in 0..n {
            for j in i.saturating_sub(bw)..(i + bw + 1).min(n) {
                let v: f64 = (0..n).map(|k| bm[i * n + k] * bm[j * n + k]).sum();
                a.set(i, j, v);
            }
        }
        a
    }

    /// Assembled simply supported Euler–Bernoulli beam, `A0 = a0·M + K` (bw = 3), with the
    /// transverse displacement constrained at both ends.
    fn beam_a0(elements: usize) -> BandMatrix {
        let (len, ei, rho_a) = (1.5 / elements as f64, 2.1e11 * 8.3e-9, 7850.0 * 6e-4);
        let a0 = 4.0 / (1e-4_f64 * 1e-4);
        let l = len;
        let k = [
            12.0,
            6.0 * l,
            -12.0,
            6.0 * l,
            6.0 * l,
            4.0 * l * l,
            -6.0 * l,
            2.0 * l * l,
            -12.0,
            -6.0 * l,
            12.0,
            -6.0 * l,
            6.0 * l,
            2.0 * l * l,
            -6.0 * l,
            4.0 * l * l,
        ]
        .map(|v| v * ei / (l * l * l));
        let mm = [
            156.0,
            22.0 * l,
            54.0,
            -13.0 * l,
            22.0 * l,
            4.0 * l * l,
            13.0 * l,
            -3.0 * l * l,
            54.0,
            13.0 * l,
            156.0,
            -22.0 * l,
            -13.0 * l,
            -3.0 * l * l,
            -22.0 * l,
            4.0 * l * l,
        ]
        .map(|v| v * rho_a * l / 420.0);
        let n = 2 * (elements + 1);
        let mut kg = BandMatrix::zeros(n, 3);
        let mut mg = BandMatrix::zeros(n, 3);
        for e in 0..elements {
            kg.add_block(2 * e, 4, &k);
            mg.add_block(2 * e, 4, &mm);
        }
        kg.scaled_add(a0, &mg);
        kg.constrain(0);
        kg.constrain(n - 2);
        kg
    }

    fn dense_solve_faer(n: usize, a: &[f64], b: &[f64]) -> Vec<f64> {
        let am = Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
        let bm = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
        let x = am.partial_piv_lu().solve(&bm);
        (0..n).map(|i| x[(i, 0)]).collect()
    }

    fn rel_err(x: &[f64], r: &[f64]) -> f64 {
        let num = x
            .iter()
            .zip(r)
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        let den = r.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        num / den.max(f64::MIN_POSITIVE)
    }

    /// Random non-symmetric block of size m with entries of magnitude ~`mag`.
    fn random_block(m: usize, mag: f64, rng: &mut Rng) -> Vec<f64> {
        (0..m * m).map(|_| mag * rng.sym()).collect()
    }

    fn with_block_dense(a: &BandMatrix, p: usize, e: &[f64]) -> Vec<f64> {
        let n = a.n();
        let m = a.bw() + 1;
        let mut d = a.to_dense();
        for r in 0..m {
            for c in 0..m {
                d[(p + r) * n + p + c] += e[r * m + c];
            }
        }
        d
    }

    /// Checks plain and block solves against faer's dense LU for every admissible p.
    fn check_all(a: &BandMatrix, e_mag: f64, rng: &mut Rng, tol: f64) {
        let n = a.n();
        let f = TwistedFactor::new(a).expect("factorization");
        let m = f.block_size();
        assert_eq!(m, a.bw() + 1);
        assert_eq!(f.n(), n);

        let b = rng.vec(n);
        let mut x = b.clone();
        f.solve_in_place(&mut x);
        let xr = dense_solve_faer(n, &a.to_dense(), &b);
        let err = rel_err(&x, &xr);
        assert!(err < tol, "plain solve n={n} bw={}: err {err:e}", a.bw());

        for p in 0..=n - m {
            let e = random_block(m, e_mag, rng);
            let b = rng.vec(n);
            let mut x = b.clone();
            f.solve_with_block_in_place(p, &e, &mut x)
                .expect("block solve");
            let xr = dense_solve_faer(n, &with_block_dense(a, p, &e), &b);
            let err = rel_err(&x, &xr);
            assert!(
                err < tol,
                "block solve n={n} bw={} p={p}: err {err:e}",
                a.bw()
            );
        }
    }

    #[test]
    fn spd_plain_and_block_all_positions() {
        let mut rng = Rng::new(1);
        for bw in 0..=3 {
            for n in [bw + 1, 5, 17, 200] {
                if n < bw + 1 {
                    continue;
                }
                let a = random_dd_spd(n, bw, &mut rng);
                check_all(&a, 1.0, &mut rng, 1e-10);
                let a = random_bbt(n, bw, &mut rng);
                check_all(&a, 1.0, &mut rng, 1e-10);
            }
        }
    }

    /// Several blocks (apart, overlapping in part, at one position twice, on the first and
    /// last rows) against faer's dense LU of the assembled matrix: agreement to 1e-10
    /// relative (the matrices are well conditioned; the tolerance is the single block's).
    #[test]
    fn several_blocks_match_dense_lu() {
        let mut rng = Rng::new(7);
        let mut work = BlocksWork::default();
        for (n, positions) in [
            (40, vec![3, 20]),
            (40, vec![10, 12, 30]),
            (40, vec![0, 36]),
            (40, vec![5, 5]),
            (200, vec![100, 2, 150, 196]),
        ] {
            let a = random_bbt(n, 3, &mut rng);
            let f = TwistedFactor::new(&a).unwrap();
            let blocks: Vec<Vec<f64>> = positions
                .iter()
                .map(|_| random_block(4, 1.0, &mut rng))
                .collect();
            let mut dense = a.to_dense();
            for (&p, e) in positions.iter().zip(&blocks) {
                for r in 0..4 {
                    for c in 0..4 {
                        dense[(p + r) * n + p + c] += e[r * 4 + c];
                    }
                }
            }
            let b = rng.vec(n);
            let mut x = b.clone();
            let list: Vec<(usize, &[f64])> = positions
                .iter()
                .zip(&blocks)
                .map(|(&p, e)| (p, e.as_slice()))
                .collect();
            f.solve_with_blocks_in_place(&list, &mut x, &mut work)
                .unwrap();
            let xr = dense_solve_faer(n, &dense, &b);
            let err = rel_err(&x, &xr);
            assert!(err < 1e-10, "n={n} blocks at {positions:?}: err {err:e}");
        }
    }

    /// The fused loops of half-bandwidth 3 give the bits of the per-row substitutions
    /// (`sweep_fixed::<0>` takes every row by the general per-row functions), at every block
    /// position, including those next to the matrix's ends.
    #[test]
    fn fused_bw3_substitutions_match_the_per_row_ones_bit_for_bit() {
        let mut rng = Rng::new(7);
        for n in [4, 5, 6, 7, 8, 9, 17, 60] {
            let a = random_dd_spd(n, 3, &mut rng);
            let f = TwistedFactor::new(&a).expect("factorization");
            for p in 0..=n - 4 {
                let e = random_block(4, 1.0, &mut rng);
                let b = rng.vec(n);
                let mut fused = b.clone();
                f.solve_with_block_in_place(p, &e, &mut fused)
                    .expect("block solve");
                let mut rows = b.clone();
                f.sweep_fixed::<0>(Sweep::ForwardBoth, p, &mut rows);
                let mut red = f.schur_block(p, &e, &rows);
                dense_solve(4, &mut red.s, &mut red.rhs, &mut red.scale).expect("S");
                rows[p..p + 4].copy_from_slice(&red.rhs[..4]);
                f.sweep_fixed::<0>(Sweep::BackwardBoth, p, &mut rows);
                let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&fused), bits(&rows), "n = {n}, p = {p}");
            }
        }
    }

    /// The paired rows of half-bandwidths 1 and 3 give each row's bits of the plain per-row
    /// dot (even and odd interior row counts), and a mutation drops the paired copy.
    #[test]
    fn paired_products_match_the_per_row_dots_bit_for_bit() {
        let mut rng = Rng::new(11);
        for bw in [1, 3] {
            for n in [2 * bw + 1, 2 * bw + 2, 2 * bw + 3, 20, 21] {
                let mut a = BandMatrix::zeros(n, bw);
                for i in 0..n {
                    for j in i.saturating_sub(bw)..(i + bw + 1).min(n) {
                        a.set(i, j, rng.sym());
                    }
                }
                for round in 0..2 {
                    let x = rng.vec(n);
                    let y0 = rng.vec(n);
                    let mut y = y0.clone();
                    a.mul_vec_add(-0.7, &x, &mut y);
                    for i in 0..n {
                        let want = y0[i] + -0.7 * a.row_dot(i, &x);
                        assert_eq!(y[i].to_bits(), want.to_bits(), "bw {bw} n {n} i {i}");
                    }
                    // a changed entry must reach the next product (round 1)
                    a.add(n / 2, n / 2, 1.5 + f64::from(round));
                }
            }
        }
    }

    /// `solve_with_block_in_place_each` hands every unknown over exactly once, with the bits
    /// of `solve_with_block_in_place`, at every block position.
    #[test]
    fn each_hands_over_every_unknown_once() {
        let mut rng = Rng::new(12);
        for (n, bw) in [(4, 3), (9, 3), (17, 3), (40, 3), (12, 1)] {
            let a = random_dd_spd(n, bw, &mut rng);
            let f = TwistedFactor::new(&a).expect("factorization");
            for p in 0..=n - bw - 1 {
                let e = random_block(bw + 1, 1.0, &mut rng);
                let b = rng.vec(n);
                let mut want = b.clone();
                f.solve_with_block_in_place(p, &e, &mut want)
                    .expect("solve");
                let mut got = b.clone();
                let seen = std::cell::RefCell::new(vec![None; n]);
                let put = |i: usize, x: f64| {
                    let mut s = seen.borrow_mut();
                    assert!(s[i].is_none(), "row {i} twice");
                    s[i] = Some(x.to_bits());
                };
                f.solve_with_block_in_place_each(p, &e, &mut got, |i, xs: &[f64]| {
                    for (k, &x) in xs.iter().enumerate() {
                        put(i + k, x);
                    }
                })
                .expect("solve");
                let bits = |x: &[f64]| x.iter().map(|v| Some(v.to_bits())).collect::<Vec<_>>();
                assert_eq!(bits(&got), bits(&want), "n {n} p {p}");
                assert_eq!(*seen.borrow(), bits(&want), "n {n} p {p}");
            }
        }
    }

    #[test]
    fn zero_block_equals_plain_solve() {
        let mut rng = Rng::new(2);
        let a = random_bbt(23, 3, &mut rng);
        let f = TwistedFactor::new(&a).unwrap();
        let b = rng.vec(23);
        let mut x0 = b.clone();
        f.solve_in_place(&mut x0);
        for p in 0..=23 - 4 {
            let mut x = b.clone();
            f.solve_with_block_in_place(p, &[0.0; 16], &mut x).unwrap();
            assert!(rel_err(&x, &x0) < 1e-13, "p = {p}");
        }
    }

    #[test]
    fn wider_band_up_to_max_block() {
        let mut rng = Rng::new(3);
        for bw in [4, 7] {
            for n in [bw + 1, bw + 2, 40] {
                let a = random_dd_spd(n, bw, &mut rng);
                check_all(&a, 1.0, &mut rng, 1e-10);
            }
        }
        let a = random_dd_spd(20, 8, &mut rng);
        assert_eq!(
            TwistedFactor::new(&a).unwrap_err(),
            BandError::BandTooWide { bw: 8, max: 8 }
        );
    }

    #[test]
    fn constrained_rows_and_columns() {
        let mut rng = Rng::new(4);
        for bw in 1..=3 {
            let n = 30;
            let mut a = random_bbt(n, bw, &mut rng);
            for k in [0, 1, 7, n - 2, n - 1] {
                a.constrain(k);
            }
            let d = a.to_dense();
            assert_eq!(d[7 * n + 7], 1.0);
            assert!((0..n).filter(|&j| j != 7).all(|j| d[7 * n + j] == 0.0));
            assert!((0..n).filter(|&i| i != 7).all(|i| d[i * n + 7] == 0.0));
            check_all(&a, 1.0, &mut rng, 1e-10);
        }
    }

    #[test]
    fn beam_matrix_with_moving_mass_block() {
        // Realistic scaling: rotational rows are ~L² smaller than translational ones.
        let mut rng = Rng::new(5);
        let elements = 40;
        let a = beam_a0(elements);
        let n = a.n();
        let f = TwistedFactor::new(&a).unwrap();
        let scale = (0..n).fold(0.0_f64, |s, i| s.max(a.get(i, i).abs()));
        let m = f.block_size();
        for p in 0..=n - m {
            // Non-symmetric "mass + Coriolis" block: c1·N Nᵀ + c2·N Gᵀ.
            let nn = rng.vec(m);
            let g = rng.vec(m);
            let e: Vec<f64> = (0..m * m)
                .map(|k| 0.3 * scale * (nn[k / m] * nn[k % m] + 0.5 * nn[k / m] * g[k % m]))
                .collect();
            let b = rng.vec(n);
            let mut x = b.clone();
            f.solve_with_block_in_place(p, &e, &mut x).unwrap();
            let xr = dense_solve_faer(n, &with_block_dense(&a, p, &e), &b);
            let err = rel_err(&x, &xr);
            assert!(err < 1e-9, "p = {p}: err {err:e}");
        }
    }

    #[test]
    fn mul_vec_matches_dense() {
        let mut rng = Rng::new(6);
        for (n, bw) in [(1, 0), (4, 3), (5, 1), (17, 2), (30, 3), (3, 5)] {
            let mut a = BandMatrix::zeros(n, bw);
            for i in 0..n {
                for j in i.saturating_sub(bw)..(i + bw + 1).min(n) {
                    a.set(i, j, rng.sym());
                }
            }
            let d = a.to_dense();
            let x = rng.vec(n);
            let mut y = vec![0.0; n];
            a.mul_vec(&x, &mut y);
            for i in 0..n {
                let r: f64 = (0..n).map(|j| d[i * n + j] * x[j]).sum();
                assert!((y[i] - r).abs() < 1e-14, "n={n} bw={bw} i={i}");
            }
            let mut y2 = y.clone();
            a.mul_vec_add(-2.0, &x, &mut y2);
            for i in 0..n {
                assert!((y2[i] + y[i]).abs() < 1e-14);
            }
        }
    }

    #[test]
    fn accessors_blocks_and_scaled_add() {
        let mut a = BandMatrix::zeros(5, 1);
        assert_eq!((a.n(), a.bw()), (5, 1));
        a.set(0, 1, 2.0);
        a.add(0, 1, 1.0);
        assert_eq!(a.get(0, 1), 3.0);
        assert_eq!(a.get(0, 4), 0.0);
        a.add_block(3, 2, &[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(
            (a.get(3, 3), a.get(3, 4), a.get(4, 3), a.get(4, 4)),
            (1.0, 2.0, 3.0, 4.0)
        );
        let b = a.clone();
        a.scaled_add(-1.0, &b);
        assert!(a.to_dense().iter().all(|&v| v == 0.0));
    }

    #[test]
    #[should_panic(expected = "outside")]
    fn set_outside_band_panics() {
        BandMatrix::zeros(5, 1).set(0, 2, 1.0);
    }

    #[test]
    fn singular_matrices_give_errors() {
        // Zero row.
        let mut a = BandMatrix::zeros(6, 1);
        for i in 0..6 {
            a.set(i, i, 2.0);
        }
        a.set(3, 3, 0.0);
        assert_eq!(
            TwistedFactor::new(&a).unwrap_err(),
            BandError::Singular { row: 3 }
        );
        // Rank-deficient: [[1, 1], [1, 1]].
        let mut a = BandMatrix::zeros(2, 1);
        for (i, j) in [(0, 0), (0, 1), (1, 0), (1, 1)] {
            a.set(i, j, 1.0);
        }
        assert!(matches!(
            TwistedFactor::new(&a),
            Err(BandError::Singular { .. })
        ));
        // Tiny pivot relative to the row.
        let mut a = BandMatrix::zeros(3, 1);
        a.set(0, 0, 1.0);
        a.set(1, 1, 1e-20);
        a.set(1, 2, 1.0);
        a.set(2, 1, 1.0);
        a.set(2, 2, 1.0);
        assert!(matches!(
            TwistedFactor::new(&a),
            Err(BandError::Singular { .. })
        ));
        // NaN entry.
        let mut a = BandMatrix::zeros(3, 1);
        for i in 0..3 {
            a.set(i, i, 1.0);
        }
        a.set(1, 0, f64::NAN);
        assert!(TwistedFactor::new(&a).is_err());
        // Too small.
        assert_eq!(
            TwistedFactor::new(&BandMatrix::zeros(3, 3)).unwrap_err(),
            BandError::TooSmall { n: 3, block: 4 }
        );
    }

    /// Regression: the pivot test of the block solve used one scale for the whole block, so
    /// the exact unit row of a fixed DOF next to stiffness rows of ~1e13 (a 1 500-element beam:
    /// 12EI/h³) was rejected as a "tiny pivot at row 0". Each row is now judged against its own
    /// terms.
    #[test]
    fn unit_row_of_a_fixed_dof_next_to_stiff_rows_is_not_a_tiny_pivot() {
        let mut rng = Rng::new(11);
        let base = random_dd_spd(10, 3, &mut rng);
        let mut a = BandMatrix::zeros(10, 3);
        a.scaled_add(1e15, &base);
        a.constrain(0);
        let f = TwistedFactor::new(&a).unwrap();
        let mut e = random_block(4, 1e12, &mut rng);
        for c in 0..4 {
            e[c] = 0.0; // the block, too, vanishes on the fixed DOF
            e[4 * c] = 0.0;
        }
        let b: Vec<f64> = (0..10)
            .map(|i| if i == 0 { 0.0 } else { 1.0 + i as f64 })
            .collect();
        let mut x = b.clone();
        f.solve_with_block_in_place(0, &e, &mut x).unwrap();
        let xr = dense_solve_faer(10, &with_block_dense(&a, 0, &e), &b);
        assert!(rel_err(&x, &xr) < 1e-10, "{}", rel_err(&x, &xr));
        assert_eq!(x[0], 0.0);
    }

    #[test]
    fn singular_block_gives_error() {
        let mut rng = Rng::new(7);
        let a = random_dd_spd(4, 3, &mut rng);
        let f = TwistedFactor::new(&a).unwrap();
        // E = −A0 makes A0 + E = 0.
        let e: Vec<f64> = a.to_dense().iter().map(|v| -v).collect();
        let mut b = vec![1.0; 4];
        assert_eq!(
            f.solve_with_block_in_place(0, &e, &mut b),
            Err(BandError::Singular { row: 0 })
        );
        // Block making the Schur complement singular in the middle of a larger matrix.
        let a = random_dd_spd(12, 1, &mut rng);
        let f = TwistedFactor::new(&a).unwrap();
        // With b_T = b_R = 0 and E = 0, x_B = S0⁻¹ b_B where S0 is the Schur complement of A0
        // onto B = {5, 6}: collect S0⁻¹ column by column, invert it, and use E = −S0.
        let mut probe = vec![0.0; 12];
        let mut s = [0.0; 4];
        for c in 0..2 {
            probe.fill(0.0);
            probe[5 + c] = 1.0;
            f.solve_with_block_in_place(5, &[0.0; 4], &mut probe)
                .unwrap();
            s[c] = probe[5];
            s[2 + c] = probe[6];
        }
        let det = s[0] * s[3] - s[1] * s[2];
        let sinv = [s[3] / det, -s[1] / det, -s[2] / det, s[0] / det];
        let e = sinv.map(|v| -v);
        let mut b = vec![1.0; 12];
        assert!(matches!(
            f.solve_with_block_in_place(5, &e, &mut b),
            Err(BandError::Singular { .. })
        ));
        let mut b = vec![1.0; 12];
        assert_eq!(
            f.solve_with_block_in_place(11, &e, &mut b),
            Err(BandError::BlockOutOfRange {
                p: 11,
                block: 2,
                n: 12
            })
        );
    }

    proptest! {
        #[test]
        fn prop_block_solve_residual(
            bw in 0usize..=4,
            extra in 0usize..40,
            seed in any::<u64>(),
            pfrac in 0.0f64..=1.0,
            bbt in any::<bool>(),
        ) {
            let n = bw + 1 + extra;
            let m = bw + 1;
            let mut rng = Rng::new(seed);
            let a = if bbt { random_bbt(n, bw, &mut rng) } else { random_dd_spd(n, bw, &mut rng) };
            let f = TwistedFactor::new(&a).unwrap();
            let p = ((n - m) as f64 * pfrac).round() as usize;
            let e = random_block(m, 1.0, &mut rng);
            let b = rng.vec(n);
            let mut x = b.clone();
            f.solve_with_block_in_place(p, &e, &mut x).unwrap();
            let xr = dense_solve_faer(n, &with_block_dense(&a, p, &e), &b);
            prop_assert!(rel_err(&x, &xr) < 1e-9);
            // Residual of (A0 + E) x − b.
            let mut r = vec![0.0; n];
            a.mul_vec(&x, &mut r);
            for rr in 0..m {
                for c in 0..m {
                    r[p + rr] += e[rr * m + c] * x[p + c];
                }
            }
            let res = r.iter().zip(&b).fold(0.0_f64, |s, (u, v)| s.max((u - v).abs()));
            prop_assert!(res < 1e-11, "residual {res:e}");
        }
    }

    /// Timing of `solve_with_block_in_place` (bw = 3); run with
    /// `cargo test --release -p moving-mass --lib banded::tests::timing -- --ignored --nocapture`.
    #[test]
    #[ignore]
    fn timing() {
        use std::hint::black_box;
        use std::time::Instant;
        for elements in [199, 1999] {
            let a = beam_a0(elements);
            let n = a.n();
            let t0 = Instant::now();
            let f = TwistedFactor::new(&a).unwrap();
            let t_fact = t0.elapsed();
            let mut rng = Rng::new(8);
            let e = random_block(4, 1e3, &mut rng);
            let b = rng.vec(n);
            let mut x = b.clone();
            let reps = if n < 1000 { 200_000 } else { 20_000 };
            let t0 = Instant::now();
            for k in 0..reps {
                x.copy_from_slice(&b);
                let p = 2 * (k % elements);
                f.solve_with_block_in_place(black_box(p), black_box(&e), black_box(&mut x))
                    .unwrap();
            }
            let per = t0.elapsed().as_secs_f64() / reps as f64 * 1e6;
            let t0 = Instant::now();
            for _ in 0..reps {
                x.copy_from_slice(&b);
                f.solve_in_place(black_box(&mut x));
            }
            let per_plain = t0.elapsed().as_secs_f64() / reps as f64 * 1e6;
            println!(
                "n = {n}, bw = 3: factorization {:.1} µs, solve_with_block_in_place {per:.2} µs, \
                 solve_in_place {per_plain:.2} µs",
                t_fact.as_secs_f64() * 1e6
            );
        }
    }
}

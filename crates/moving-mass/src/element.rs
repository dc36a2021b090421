//! One element: the paper's eq. (1)-(2) and the Hermite / linear shape functions.
//!
//! Local DOF order of the bending part: (v_j, r_j, v_k, r_k), with r the rotation itself (rad)
//! rather than the paper's h·r; the axial part is (u_j, u_k). Both choices describe the same
//! physics when used consistently (see `docs/paper-notes.md`).

/// 4×4 bending stiffness of an element of length h (m) and bending stiffness EI (N·m²):
/// k = EI/h³ [[12, 6h, −12, 6h], [6h, 4h², −6h, 2h²], [−12, −6h, 12, −6h], [6h, 2h², −6h, 4h²]].
pub fn bending_stiffness(ei: f64, h: f64) -> [[f64; 4]; 4] {
    let c = ei / (h * h * h);
    let h2 = h * h;
    [
        [12.0 * c, 6.0 * h * c, -12.0 * c, 6.0 * h * c],
        [6.0 * h * c, 4.0 * h2 * c, -6.0 * h * c, 2.0 * h2 * c],
        [-12.0 * c, -6.0 * h * c, 12.0 * c, -6.0 * h * c],
        [6.0 * h * c, 2.0 * h2 * c, -6.0 * h * c, 4.0 * h2 * c],
    ]
}

/// 4×4 consistent bending mass of an element (ρA in kg/m, h in m):
/// m = ρAh/420 [[156, 22h, 54, −13h], [22h, 4h², 13h, −3h²], [54, 13h, 156, −22h],
/// [−13h, −3h², −22h, 4h²]].
pub fn bending_mass(rho_a: f64, h: f64) -> [[f64; 4]; 4] {
    let c = rho_a * h / 420.0;
    let h2 = h * h;
    [
        [156.0 * c, 22.0 * h * c, 54.0 * c, -13.0 * h * c],
        [22.0 * h * c, 4.0 * h2 * c, 13.0 * h * c, -3.0 * h2 * c],
        [54.0 * c, 13.0 * h * c, 156.0 * c, -22.0 * h * c],
        [-13.0 * h * c, -3.0 * h2 * c, -22.0 * h * c, 4.0 * h2 * c],
    ]
}

/// 2×2 axial stiffness EA/h [[1, −1], [−1, 1]] (EA in N, h in m).
pub fn axial_stiffness(ea: f64, h: f64) -> [[f64; 2]; 2] {
    let c = ea / h;
    [[c, -c], [-c, c]]
}

/// 2×2 consistent axial mass ρAh/6 [[2, 1], [1, 2]] (the paper's ρAh/420 · [140, 70]).
pub fn axial_mass(rho_a: f64, h: f64) -> [[f64; 2]; 2] {
    let c = rho_a * h / 6.0;
    [[2.0 * c, c], [c, 2.0 * c]]
}

/// Consistent nodal load of a uniform transverse load q (N/m, +y up) on an element:
/// [q h/2, q h²/12, q h/2, −q h²/12] (the far-end moment is negative: erratum 2).
pub fn uniform_load(q: f64, h: f64) -> [f64; 4] {
    [
        q * h / 2.0,
        q * h * h / 12.0,
        q * h / 2.0,
        -q * h * h / 12.0,
    ]
}

/// Hermite shape functions at ξ = (x − x_j)/h ∈ [0, 1] and their first and second derivatives
/// with respect to x (1/m, 1/m²): w(x) = N·(v_j, r_j, v_k, r_k).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hermite {
    /// N(ξ): [1 − 3ξ² + 2ξ³, h(ξ − 2ξ² + ξ³), 3ξ² − 2ξ³, h(ξ³ − ξ²)].
    pub n: [f64; 4],
    /// dN/dx.
    pub dn: [f64; 4],
    /// d²N/dx².
    pub ddn: [f64; 4],
}

impl Hermite {
    /// Shape functions of an element of length h (m) at local coordinate ξ.
    pub fn at(xi: f64, h: f64) -> Self {
        let (x2, x3) = (xi * xi, xi * xi * xi);
        let n = [
            1.0 - 3.0 * x2 + 2.0 * x3,
            h * (xi - 2.0 * x2 + x3),
            3.0 * x2 - 2.0 * x3,
            h * (x3 - x2),
        ];
        let dn = [
            (-6.0 * xi + 6.0 * x2) / h,
            1.0 - 4.0 * xi + 3.0 * x2,
            (6.0 * xi - 6.0 * x2) / h,
            3.0 * x2 - 2.0 * xi,
        ];
        let ddn = [
            (-6.0 + 12.0 * xi) / (h * h),
            (-4.0 + 6.0 * xi) / h,
            (6.0 - 12.0 * xi) / (h * h),
            (6.0 * xi - 2.0) / h,
        ];
        Self { n, dn, ddn }
    }
}

/// Linear axial shape functions [1 − ξ, ξ].
pub fn linear(xi: f64) -> [f64; 2] {
    [1.0 - xi, xi]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn symmetric<const N: usize>(m: &[[f64; N]; N]) -> bool {
        (0..N).all(|i| (0..N).all(|j| (m[i][j] - m[j][i]).abs() <= 1e-12 * m[i][i].abs()))
    }

    #[test]
    fn element_matrices_are_symmetric() {
        assert!(symmetric(&bending_stiffness(2.0e5, 0.05)));
        assert!(symmetric(&bending_mass(7.0, 0.05)));
        assert!(symmetric(&axial_stiffness(1.8e8, 0.05)));
        assert!(symmetric(&axial_mass(7.0, 0.05)));
    }

    #[test]
    fn translational_mass_sums_to_rho_a_h() {
        let (ra, h) = (7.039877, 0.05);
        let m = bending_mass(ra, h);
        // a rigid translation (1, 0, 1, 0) carries the whole element mass
        let t = [1.0, 0.0, 1.0, 0.0];
        let total: f64 = (0..4)
            .map(|i| (0..4).map(|j| t[i] * m[i][j] * t[j]).sum::<f64>())
            .sum();
        assert!((total - ra * h).abs() < 1e-14);
        let a = axial_mass(ra, h);
        assert!((a[0][0] + a[0][1] + a[1][0] + a[1][1] - ra * h).abs() < 1e-14);
    }

    #[test]
    fn rigid_body_modes_have_no_strain_energy() {
        let (ei, h) = (215_072.0, 0.05);
        let k = bending_stiffness(ei, h);
        // translation and rotation about node j: (1,0,1,0) and (0,1,h,1)
        for mode in [[1.0, 0.0, 1.0, 0.0], [0.0, 1.0, h, 1.0]] {
            for row in &k {
                let f: f64 = row.iter().zip(mode).map(|(a, b)| a * b).sum();
                assert!(f.abs() < 1e-6 * ei / (h * h * h));
            }
        }
    }

    #[test]
    fn hermite_derivatives_match_finite_differences() {
        let h = 0.3;
        let eps = 1e-6;
        for &xi in &[0.1, 0.37, 0.8] {
            let s = Hermite::at(xi, h);
            let a = Hermite::at(xi + eps / h, h);
            let b = Hermite::at(xi - eps / h, h);
            for i in 0..4 {
                assert!(((a.n[i] - b.n[i]) / (2.0 * eps) - s.dn[i]).abs() < 1e-7);
                assert!(((a.dn[i] - b.dn[i]) / (2.0 * eps) - s.ddn[i]).abs() < 1e-5);
            }
            // partition of unity for translation
            assert!((s.n[0] + s.n[2] - 1.0).abs() < 1e-15);
        }
    }
}

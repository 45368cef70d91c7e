//! Eigen decomposition of a symmetric 3x3 matrix by cyclic Jacobi rotations (Golub and Van Loan,
//! "Matrix Computations", section 8.5): slow-converging matrices do not exist at this size, and
//! the result is orthonormal to rounding whatever the eigenvalue multiplicities, which closed-form
//! solvers with absolute thresholds do not guarantee for tiny or huge covariances.

use crate::math::{Mat3, Real, Vec3};

/// Eigenvalues in decreasing order and their unit eigenvectors (the columns of `vectors`, which
/// form a right-handed orthonormal frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SymmetricEigen {
    /// The eigenvalues, largest first (`x >= y >= z`).
    pub values: Vec3,
    /// Column `i` is the unit eigenvector of `values[i]`.
    pub vectors: Mat3,
}

/// The eigen decomposition of the symmetric matrix `m` (only its lower triangle is read).
/// Deterministic: ties between equal eigenvalues keep the order Jacobi leaves them in.
///
/// ```
/// use boxgrasp::geometry::symmetric_eigen;
/// use boxgrasp::math::{Mat3, Vec3};
/// let e = symmetric_eigen(Mat3::from_diagonal(Vec3::new(1.0, 3.0, 2.0)));
/// assert_eq!(e.values, Vec3::new(3.0, 2.0, 1.0));
/// assert_eq!(e.vectors.col(0).abs(), Vec3::Y);
/// ```
pub fn symmetric_eigen(m: Mat3) -> SymmetricEigen {
    let mut a = [[0.0; 3]; 3];
    for (r, row) in a.iter_mut().enumerate() {
        for (c, value) in row.iter_mut().enumerate() {
            let (i, j) = if r >= c { (r, c) } else { (c, r) };
            *value = m.col(j)[i];
        }
    }
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..64 {
        let off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
        let diag = a[0][0] * a[0][0] + a[1][1] * a[1][1] + a[2][2] * a[2][2];
        if off <= Real::EPSILON * Real::EPSILON * diag || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            rotate(&mut a, &mut v, p, q);
        }
    }
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| a[j][j].total_cmp(&a[i][i]).then(i.cmp(&j)));
    let column = |k: usize| Vec3::new(v[0][k], v[1][k], v[2][k]);
    let (x, y) = (column(order[0]), column(order[1]));
    SymmetricEigen {
        values: Vec3::new(a[order[0]][order[0]], a[order[1]][order[1]], a[order[2]][order[2]]),
        vectors: Mat3::from_cols(x, y, x.cross(y)),
    }
}

/// One Jacobi rotation zeroing `a[p][q]`; `v` accumulates the rotations (its columns are the
/// eigenvector estimates).
fn rotate(a: &mut [[Real; 3]; 3], v: &mut [[Real; 3]; 3], p: usize, q: usize) {
    let apq = a[p][q];
    if apq == 0.0 {
        return;
    }
    let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
    let t = if theta.abs() > 1e150 {
        0.5 / theta
    } else {
        theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
    };
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    a[p][p] -= t * apq;
    a[q][q] += t * apq;
    a[p][q] = 0.0;
    a[q][p] = 0.0;
    let r = 3 - p - q;
    let (arp, arq) = (a[r][p], a[r][q]);
    a[r][p] = c * arp - s * arq;
    a[p][r] = a[r][p];
    a[r][q] = s * arp + c * arq;
    a[q][r] = a[r][q];
    for row in v.iter_mut() {
        let (vp, vq) = (row[p], row[q]);
        row[p] = c * vp - s * vq;
        row[q] = s * vp + c * vq;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(m: Mat3) {
        let e = symmetric_eigen(m);
        let scale =
            m.x_axis.abs().max(m.y_axis.abs()).max(m.z_axis.abs()).max_element().max(1e-300);
        for k in 0..3 {
            let residual = m * e.vectors.col(k) - e.vectors.col(k) * e.values[k];
            assert!(residual.length() <= 1e-12 * scale, "residual {residual} for {m}");
        }
        assert!(e.values.x >= e.values.y && e.values.y >= e.values.z);
        assert!((e.vectors.determinant() - 1.0).abs() < 1e-12);
        assert!((e.vectors.transpose() * e.vectors).abs_diff_eq(Mat3::IDENTITY, 1e-12));
    }

    #[test]
    fn random_symmetric_matrices_and_repeated_eigenvalues() {
        let rotation =
            Mat3::from_quat(crate::math::Quat::from_euler(glam::EulerRot::XYZ, 0.3, -1.2, 2.0));
        for diag in [
            Vec3::new(3.0, 2.0, 1.0),
            Vec3::new(1.0, 1.0, 1.0),
            Vec3::new(5.0, 5.0, 0.0),
            Vec3::new(1e-12, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1e12, 1e-3, -4.0),
        ] {
            check(rotation * Mat3::from_diagonal(diag) * rotation.transpose());
        }
        check(Mat3::from_cols(
            Vec3::new(4.0, 1.0, -2.0),
            Vec3::new(1.0, 2.0, 0.0),
            Vec3::new(-2.0, 0.0, 3.0),
        ));
    }
}

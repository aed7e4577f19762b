//! A numeric check that the mass matrix M(q) of a built arm is positive definite at a few
//! deterministic configurations inside its region, with the nominal parameters.
//!
//! M(q) = Σ_k Jₖᵀ Iₖ Jₖ + diag(armature), where Iₖ is body k's 6×6 spatial inertia about its own
//! origin (in its own axes) and Jₖ its body-frame Jacobian. A body whose inertia is invisible to a
//! joint (a point mass on the joint's axis, a massless chain) makes M singular: forward dynamics
//! and every controller that inverts M are then undefined, so the reader warns and
//! `armgen check` refuses.

use nalgebra::{DMatrix, Matrix3, Vector3};

use crate::model::{Arm, JointKind, Pose};

/// Number of sampled configurations.
pub const SAMPLES: usize = 8;

/// M is taken as singular when its smallest eigenvalue is at most this fraction of its largest.
pub const RELATIVE_EIGEN_TOLERANCE: f64 = 1e-10;

fn mat(p: &Pose) -> (Matrix3<f64>, Vector3<f64>) {
    (
        Matrix3::from_fn(|i, j| p.rot[i][j]),
        Vector3::new(p.trans[0], p.trans[1], p.trans[2]),
    )
}

/// M(q) at parameters `theta` (SI units: kg·m² for revolute rows and columns, kg for prismatic),
/// by the body-Jacobian sum; armature added on the diagonal.
pub fn mass_matrix(arm: &Arm, theta: &[f64], q: &[f64]) -> DMatrix<f64> {
    let n = arm.dof();
    // World pose of each body, and each joint's twist (ω, v at the world origin).
    let mut world: Vec<Pose> = Vec::with_capacity(n);
    let mut twist: Vec<(Vector3<f64>, Vector3<f64>)> = Vec::with_capacity(n);
    for (i, b) in arm.bodies.iter().enumerate() {
        let parent = b.parent.map_or(Pose::IDENTITY, |p| world[p]);
        let joint = parent.compose(&b.pre);
        let (r, p) = mat(&joint);
        let u = r * Vector3::new(b.axis[0], b.axis[1], b.axis[2]);
        twist.push(match b.kind {
            JointKind::Revolute => (u, p.cross(&u)),
            JointKind::Prismatic => (Vector3::zeros(), u),
        });
        world.push(
            joint
                .compose(&Pose::joint_motion(b.kind, b.axis, q[i] + b.offset))
                .compose(&b.post),
        );
    }
    let ancestor = |a: usize, mut k: usize| loop {
        if k == a {
            return true;
        }
        match arm.bodies[k].parent {
            Some(p) => k = p,
            None => return false,
        }
    };
    let mut m = DMatrix::zeros(n, n);
    for (k, body) in arm.bodies.iter().enumerate() {
        let p: Vec<f64> = body.inertia.iter().map(|a| a.eval(theta)).collect();
        let mass = p[0];
        let h = Vector3::new(p[1], p[2], p[3]);
        let io = Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]);
        let (r, t) = mat(&world[k]);
        // Joint j's twist seen in body k's frame at its origin.
        let cols: Vec<Option<(Vector3<f64>, Vector3<f64>)>> = (0..n)
            .map(|j| {
                ancestor(j, k).then(|| {
                    let (w, v) = twist[j];
                    (r.transpose() * w, r.transpose() * (v + w.cross(&t)))
                })
            })
            .collect();
        // ½ [ω;v]ᵀ [[I_o, [h]×], [[h]×ᵀ, m]] [ω;v]: the kinetic energy about the body origin.
        let force =
            |(w, v): (Vector3<f64>, Vector3<f64>)| (io * w + h.cross(&v), v * mass - h.cross(&w));
        for i in 0..n {
            let Some(si) = cols[i] else { continue };
            let (fi, li) = force(si);
            for j in 0..n {
                let Some((wj, vj)) = cols[j] else { continue };
                m[(i, j)] += wj.dot(&fi) + vj.dot(&li);
            }
        }
    }
    for (i, b) in arm.bodies.iter().enumerate() {
        m[(i, i)] += b.armature.eval(theta);
    }
    m
}

/// Deterministic configurations inside the region: the centre, then points of a Kronecker
/// (additive recurrence) sequence with irrational steps √pᵢ mod 1.
pub fn sample_configurations(arm: &Arm) -> Vec<Vec<f64>> {
    const PRIMES: [f64; 16] = [
        2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0, 23.0, 29.0, 31.0, 37.0, 41.0, 43.0, 47.0, 53.0,
    ];
    (0..SAMPLES)
        .map(|s| {
            arm.region
                .q
                .iter()
                .enumerate()
                .map(|(i, [lo, hi])| {
                    let frac = if s == 0 {
                        0.5
                    } else {
                        let step = PRIMES[i % PRIMES.len()].sqrt() + (i / PRIMES.len()) as f64;
                        (s as f64 * step).fract()
                    };
                    lo + (hi - lo) * frac
                })
                .collect()
        })
        .collect()
}

/// The first sampled configuration at which M(q) (nominal θ) is not positive definite: the body
/// (joint) with the largest component of the null eigenvector, q, and the smallest eigenvalue.
pub fn first_singular_sample(arm: &Arm) -> Option<(usize, Vec<f64>, f64)> {
    let theta = arm.theta_nominal();
    for q in sample_configurations(arm) {
        let m = mass_matrix(arm, &theta, &q);
        let eig = m.symmetric_eigen();
        let (imin, lmin) = eig
            .eigenvalues
            .iter()
            .copied()
            .enumerate()
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let lmax = eig.eigenvalues.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        // NaN counts as singular too.
        if lmin.is_nan() || lmin <= RELATIVE_EIGEN_TOLERANCE * lmax {
            let v = eig.eigenvectors.column(imin);
            let b = (0..v.len())
                .max_by(|a, c| v[*a].abs().total_cmp(&v[*c].abs()))
                .unwrap_or(0);
            return Some((b, q, lmin));
        }
    }
    None
}

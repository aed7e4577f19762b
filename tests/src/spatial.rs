//! Minimal 6D spatial algebra (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 2), f64.
//!
//! Written independently of `armgen-gen` so that it can serve as an oracle. Motion vectors are
//! `[ω; v]` (angular first, `v` the velocity of the point at the frame origin), force vectors are
//! `[n; f]` (moment about the frame origin first). Everything is kept in 3D blocks to stay
//! allocation-free and cheap; [`Xform::to_matrix`] and [`RigidInertia::to_matrix`] give the 6×6
//! matrices for testing.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

use armgen_gen::model::Pose;

/// A spatial motion vector `[ω; v]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Angular part ω.
    pub ang: Vector3<f64>,
    /// Linear part v (velocity of the point at the frame origin).
    pub lin: Vector3<f64>,
}

/// A spatial force vector `[n; f]`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Moment about the frame origin n.
    pub ang: Vector3<f64>,
    /// Linear force f.
    pub lin: Vector3<f64>,
}

impl Motion {
    /// The zero motion.
    pub fn zero() -> Motion {
        Motion::default()
    }

    /// `[ang; lin]`.
    pub fn new(ang: Vector3<f64>, lin: Vector3<f64>) -> Motion {
        Motion { ang, lin }
    }

    /// `k · self`.
    pub fn scale(&self, k: f64) -> Motion {
        Motion {
            ang: self.ang * k,
            lin: self.lin * k,
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Motion) -> Motion {
        Motion {
            ang: self.ang + other.ang,
            lin: self.lin + other.lin,
        }
    }

    /// Spatial cross product for motions, `self × m` (Featherstone's `crm(self)·m`).
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.ang.cross(&m.ang),
            lin: self.ang.cross(&m.lin) + self.lin.cross(&m.ang),
        }
    }

    /// Spatial cross product for forces, `self ×* f` (Featherstone's `crf(self)·f`).
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            ang: self.ang.cross(&f.ang) + self.lin.cross(&f.lin),
            lin: self.ang.cross(&f.lin),
        }
    }

    /// The scalar product with a force (power).
    pub fn dot(&self, f: &Force) -> f64 {
        self.ang.dot(&f.ang) + self.lin.dot(&f.lin)
    }

    /// As a 6-vector `[ω; v]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z,
        )
    }
}

impl Force {
    /// The zero force.
    pub fn zero() -> Force {
        Force::default()
    }

    /// `k · self`.
    pub fn scale(&self, k: f64) -> Force {
        Force {
            ang: self.ang * k,
            lin: self.lin * k,
        }
    }

    /// `self + other`.
    pub fn add(&self, other: &Force) -> Force {
        Force {
            ang: self.ang + other.ang,
            lin: self.lin + other.lin,
        }
    }

    /// `self − other`.
    pub fn sub(&self, other: &Force) -> Force {
        Force {
            ang: self.ang - other.ang,
            lin: self.lin - other.lin,
        }
    }

    /// As a 6-vector `[n; f]`.
    pub fn to_vector(&self) -> Vector6<f64> {
        Vector6::new(
            self.ang.x, self.ang.y, self.ang.z, self.lin.x, self.lin.y, self.lin.z,
        )
    }
}

/// The skew-symmetric matrix `[a]×` with `[a]× b = a × b`.
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// A Plücker coordinate transform `ᴮX_A` from frame A coordinates to frame B coordinates.
///
/// `e` rotates A coordinates into B coordinates and `r` is the position of B's origin in A
/// coordinates, so `ᴮX_A = [E 0; −E[r]× E]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Xform {
    /// Rotation from A coordinates to B coordinates.
    pub e: Matrix3<f64>,
    /// Origin of B in A coordinates.
    pub r: Vector3<f64>,
}

impl Default for Xform {
    fn default() -> Self {
        Xform::identity()
    }
}

impl Xform {
    /// The identity transform.
    pub fn identity() -> Xform {
        Xform {
            e: Matrix3::identity(),
            r: Vector3::zeros(),
        }
    }

    /// From a pose of a child frame B in its parent A (`p_A = R p_B + t`): `ᴮX_A`.
    pub fn from_pose(pose: &Pose) -> Xform {
        let rt = &pose.rot;
        let rot = Matrix3::new(
            rt[0][0], rt[0][1], rt[0][2], rt[1][0], rt[1][1], rt[1][2], rt[2][0], rt[2][1],
            rt[2][2],
        );
        Xform {
            e: rot.transpose(),
            r: Vector3::new(pose.trans[0], pose.trans[1], pose.trans[2]),
        }
    }

    /// The pose of B in A (`rot` = Eᵀ, `trans` = r).
    pub fn to_pose(&self) -> Pose {
        let r = self.e.transpose();
        Pose {
            rot: [
                [r[(0, 0)], r[(0, 1)], r[(0, 2)]],
                [r[(1, 0)], r[(1, 1)], r[(1, 2)]],
                [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
            ],
            trans: [self.r.x, self.r.y, self.r.z],
        }
    }

    /// Rotation by `angle` about the unit axis `u` (B is A rotated by `angle` about `u`).
    pub fn rotation(u: &Vector3<f64>, angle: f64) -> Xform {
        let (s, c) = angle.sin_cos();
        let k = skew(u);
        // Rodrigues: R = I + s [u]× + (1 − c) [u]×², the rotation of B in A; E = Rᵀ.
        let rot = Matrix3::identity() + k * s + k * k * (1.0 - c);
        Xform {
            e: rot.transpose(),
            r: Vector3::zeros(),
        }
    }

    /// Translation by `d` along the unit axis `u`.
    pub fn translation(u: &Vector3<f64>, d: f64) -> Xform {
        Xform {
            e: Matrix3::identity(),
            r: u * d,
        }
    }

    /// Composition: `self = ᶜX_B`, `inner = ᴮX_A`, result `ᶜX_A`.
    pub fn compose(&self, inner: &Xform) -> Xform {
        Xform {
            e: self.e * inner.e,
            r: inner.r + inner.e.transpose() * self.r,
        }
    }

    /// `X m` (motion, A → B coordinates).
    pub fn apply_motion(&self, m: &Motion) -> Motion {
        Motion {
            ang: self.e * m.ang,
            lin: self.e * (m.lin - self.r.cross(&m.ang)),
        }
    }

    /// `X* f` (force, A → B coordinates).
    pub fn apply_force(&self, f: &Force) -> Force {
        Force {
            ang: self.e * (f.ang - self.r.cross(&f.lin)),
            lin: self.e * f.lin,
        }
    }

    /// `X⁻¹ m` (motion, B → A coordinates).
    pub fn inv_apply_motion(&self, m: &Motion) -> Motion {
        let ang = self.e.transpose() * m.ang;
        Motion {
            ang,
            lin: self.e.transpose() * m.lin + self.r.cross(&ang),
        }
    }

    /// `Xᵀ f` (force, B → A coordinates).
    pub fn inv_apply_force(&self, f: &Force) -> Force {
        let lin = self.e.transpose() * f.lin;
        Force {
            ang: self.e.transpose() * f.ang + self.r.cross(&lin),
            lin,
        }
    }

    /// The 6×6 motion transform matrix.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        let lower = -self.e * skew(&self.r);
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.e);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.e);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&lower);
        x
    }
}

/// A rigid-body spatial inertia about the frame origin, from the ten standard parameters:
/// mass `m`, first moment `h = m c`, and the rotational inertia `i` about the frame origin,
/// `I_sp = [i  [h]×; [h]×ᵀ  m 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidInertia {
    /// Mass, kg.
    pub m: f64,
    /// First moment of mass `m c`, kg·m.
    pub h: Vector3<f64>,
    /// Inertia tensor about the frame origin, kg·m².
    pub i: Matrix3<f64>,
}

impl Default for RigidInertia {
    fn default() -> Self {
        RigidInertia::zero()
    }
}

impl RigidInertia {
    /// The zero inertia.
    pub fn zero() -> RigidInertia {
        RigidInertia {
            m: 0.0,
            h: Vector3::zeros(),
            i: Matrix3::zeros(),
        }
    }

    /// From the ten parameters in the armgen order `[m, mcx, mcy, mcz, ixx, ixy, iyy, ixz, iyz, izz]`.
    pub fn from_params(p: &[f64; 10]) -> RigidInertia {
        RigidInertia {
            m: p[0],
            h: Vector3::new(p[1], p[2], p[3]),
            i: Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }

    /// From mass, centre of mass and the inertia tensor about the centre of mass (parallel axes).
    pub fn from_com(m: f64, c: Vector3<f64>, i_com: Matrix3<f64>) -> RigidInertia {
        let sc = skew(&c);
        RigidInertia {
            m,
            h: c * m,
            i: i_com - sc * sc * m,
        }
    }

    /// `I v` (the momentum of a body moving with `v`).
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            ang: self.i * v.ang + self.h.cross(&v.lin),
            lin: v.lin * self.m - self.h.cross(&v.ang),
        }
    }

    /// `self + other` (both in the same coordinates).
    pub fn add(&self, other: &RigidInertia) -> RigidInertia {
        RigidInertia {
            m: self.m + other.m,
            h: self.h + other.h,
            i: self.i + other.i,
        }
    }

    /// Expressed in A coordinates given `x = ᴮX_A` and `self` in B coordinates: `xᵀ I x`.
    pub fn to_parent(&self, x: &Xform) -> RigidInertia {
        let rot = x.e.transpose();
        let p = x.r;
        let hr = rot * self.h;
        let ir = rot * self.i * x.e;
        // Parallel axes with the first moment: −m[p]×² − [p]×[h]× − [h]×[p]×, written with
        // [a]×[b]× = b aᵀ − (a·b) 1.
        let ph = p.dot(&hr);
        let shift = Matrix3::identity() * (self.m * p.norm_squared() + 2.0 * ph)
            - p * p.transpose() * self.m
            - hr * p.transpose()
            - p * hr.transpose();
        RigidInertia {
            m: self.m,
            h: hr + p * self.m,
            i: ir + shift,
        }
    }

    /// The 6×6 matrix.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut out = Matrix6::zeros();
        let sh = skew(&self.h);
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.i);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&sh);
        out.fixed_view_mut::<3, 3>(3, 0).copy_from(&sh.transpose());
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * self.m));
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_xform() -> Xform {
        let u = Vector3::new(0.3, -0.5, 0.8).normalize();
        let mut x = Xform::rotation(&u, 0.9);
        x.r = Vector3::new(0.2, -1.1, 0.7);
        x
    }

    #[test]
    fn matrices_agree_with_block_forms() {
        let x = sample_xform();
        let xm = x.to_matrix();
        let m = Motion::new(Vector3::new(0.1, 0.2, -0.3), Vector3::new(1.0, -2.0, 0.5));
        let f = Force {
            ang: Vector3::new(-0.4, 0.6, 0.2),
            lin: Vector3::new(0.3, 0.0, -1.2),
        };
        assert!((xm * m.to_vector() - x.apply_motion(&m).to_vector()).norm() < 1e-14);
        let xf = xm.try_inverse().unwrap().transpose();
        assert!((xf * f.to_vector() - x.apply_force(&f).to_vector()).norm() < 1e-13);
        assert!(
            (x.inv_apply_motion(&x.apply_motion(&m)).to_vector() - m.to_vector()).norm() < 1e-14
        );
        assert!(
            (xm.transpose() * f.to_vector() - x.inv_apply_force(&f).to_vector()).norm() < 1e-14
        );
        // Power is invariant.
        assert!((x.apply_motion(&m).dot(&x.apply_force(&f)) - m.dot(&f)).abs() < 1e-14);

        let ri = RigidInertia::from_com(
            2.5,
            Vector3::new(0.1, -0.2, 0.3),
            Matrix3::new(0.2, 0.01, -0.02, 0.01, 0.3, 0.03, -0.02, 0.03, 0.25),
        );
        let im = ri.to_matrix();
        assert!((im * m.to_vector() - ri.mul_motion(&m).to_vector()).norm() < 1e-14);
        let parent = xm.transpose() * im * xm;
        assert!((parent - ri.to_parent(&x).to_matrix()).norm() < 1e-13);
    }

    #[test]
    fn composition_and_cross_products() {
        let a = sample_xform();
        let b = Xform::translation(&Vector3::new(0.0, 0.6, 0.8), 0.7)
            .compose(&Xform::rotation(&Vector3::z(), -0.4));
        let ab = b.compose(&a);
        assert!((ab.to_matrix() - b.to_matrix() * a.to_matrix()).norm() < 1e-14);
        let v = Motion::new(Vector3::new(0.3, 0.1, -0.2), Vector3::new(0.5, 0.4, 0.1));
        let m = Motion::new(Vector3::new(-0.1, 0.7, 0.2), Vector3::new(0.0, -0.3, 0.9));
        let f = Force {
            ang: Vector3::new(1.0, 2.0, 3.0),
            lin: Vector3::new(-1.0, 0.5, 0.25),
        };
        // v×* = −(v×)ᵀ, so (v×m)·f = −m·(v×* f).
        assert!((v.cross_motion(&m).dot(&f) + m.dot(&v.cross_force(&f))).abs() < 1e-14);
        assert!(v.cross_motion(&v).to_vector().norm() < 1e-15);
    }
}

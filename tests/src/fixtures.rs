//! Hand-built [`Arm`]s for tests: the book's planar two-link arm, a pendulum, a polar R-P arm, and
//! random 3D chains and trees with physically consistent inertias.

use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use armgen_gen::model::{
    Affine, Arm, Body, InertialParams, JointKind, Param, ParamKind, Pose, Region,
};

/// The ten parameters about the body origin of a body of mass `m` with centre of mass `c` and
/// inertia tensor `i_com` about the centre of mass, all known.
pub fn known_inertia(m: f64, c: [f64; 3], i_com: [[f64; 3]; 3]) -> InertialParams {
    let io = origin_inertia(m, c, i_com);
    let v = [
        m,
        m * c[0],
        m * c[1],
        m * c[2],
        io[0][0],
        io[0][1],
        io[1][1],
        io[0][2],
        io[1][2],
        io[2][2],
    ];
    v.map(Affine::known)
}

/// Like [`known_inertia`], with the mass the uncertain parameter `θ_index` (centre of mass and
/// inertia about the centre of mass known), as `ParamKind::Mass` describes.
pub fn mass_param_inertia(index: usize, c: [f64; 3], i_com: [[f64; 3]; 3]) -> InertialParams {
    // Shift term per unit mass: |c|² 1 − c cᵀ.
    let shift = origin_inertia(1.0, c, [[0.0; 3]; 3]);
    let lin = |k: f64, constant: f64| Affine {
        constant,
        ..Affine::param(index, k)
    };
    [
        Affine::param(index, 1.0),
        Affine::param(index, c[0]),
        Affine::param(index, c[1]),
        Affine::param(index, c[2]),
        lin(shift[0][0], i_com[0][0]),
        lin(shift[0][1], i_com[0][1]),
        lin(shift[1][1], i_com[1][1]),
        lin(shift[0][2], i_com[0][2]),
        lin(shift[1][2], i_com[1][2]),
        lin(shift[2][2], i_com[2][2]),
    ]
}

fn origin_inertia(m: f64, c: [f64; 3], i_com: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let c2 = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    let mut out = i_com;
    for (i, row) in out.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e += m * (if i == j { c2 } else { 0.0 } - c[i] * c[j]);
        }
    }
    out
}

/// A body with no friction, no limits.
pub fn body(
    name: &str,
    parent: Option<usize>,
    kind: JointKind,
    pre: Pose,
    axis: [f64; 3],
    post: Pose,
    inertia: InertialParams,
) -> Body {
    Body {
        name: name.to_string(),
        joint_name: format!("{name}_joint"),
        parent,
        kind,
        pre,
        axis,
        post,
        offset: 0.0,
        inertia,
        viscous: Affine::known(0.0),
        coulomb: Affine::known(0.0),
        armature: Affine::known(0.0),
        limits: None,
        speed_limit: None,
        effort_limit: None,
    }
}

/// An arm from its bodies and parameters.
pub fn arm(name: &str, gravity: [f64; 3], bodies: Vec<Body>, params: Vec<Param>) -> Arm {
    Arm {
        name: name.to_string(),
        source: "armgen-tests fixture".to_string(),
        description: String::new(),
        gravity,
        bodies,
        params,
        motors: None,
        elasticity: None,
        region: Region::default(),
        control_period: None,
        sampling: Default::default(),
        warnings: Vec::new(),
    }
}

fn mass_param(name: &str, body: usize, nominal: f64) -> Param {
    Param {
        name: format!("{name}_m"),
        kind: ParamKind::Mass { body },
        nominal,
        min: 0.5 * nominal,
        max: 1.5 * nominal,
    }
}

/// Lewis et al., Example 3.2.2: planar two-link arm, standard DH `a1, a2`, `α = 0`, point masses
/// `m1, m2` at the link ends (the body origins), gravity `(0, −g, 0)`. θ = `[m1, m2]`.
pub fn planar_two_link(m1: f64, m2: f64, a1: f64, a2: f64, g: f64) -> Arm {
    let point = |k: usize| {
        let mut p = [0.0; 10].map(Affine::known);
        p[0] = Affine::param(k, 1.0);
        p
    };
    let b1 = body(
        "link1",
        None,
        JointKind::Revolute,
        Pose::IDENTITY,
        [0.0, 0.0, 1.0],
        Pose::translation(a1, 0.0, 0.0),
        point(0),
    );
    let b2 = body(
        "link2",
        Some(0),
        JointKind::Revolute,
        Pose::IDENTITY,
        [0.0, 0.0, 1.0],
        Pose::translation(a2, 0.0, 0.0),
        point(1),
    );
    arm(
        "planar_two_link",
        [0.0, -g, 0.0],
        vec![b1, b2],
        vec![mass_param("link1", 0, m1), mass_param("link2", 1, m2)],
    )
}

/// A single pendulum about z: mass `m` at `(l, 0, 0)` in the body frame, inertia `izz` about its
/// centre of mass, gravity `(0, −g, 0)`; q = 0 is horizontal.
pub fn pendulum(m: f64, l: f64, izz: f64, g: f64) -> Arm {
    let i_com = [
        [0.5 * izz, 0.0, 0.0],
        [0.0, 0.5 * izz, 0.0],
        [0.0, 0.0, izz],
    ];
    let b = body(
        "bob",
        None,
        JointKind::Revolute,
        Pose::IDENTITY,
        [0.0, 0.0, 1.0],
        Pose::IDENTITY,
        known_inertia(m, [l, 0.0, 0.0], i_com),
    );
    arm("pendulum", [0.0, -g, 0.0], vec![b], vec![])
}

/// A polar R-P arm in the x-y plane: a massless revolute joint about z, then a prismatic joint
/// along the rotated x axis carrying a point mass `m` at radius `q2`; gravity `(0, −g, 0)`.
pub fn polar_rp(m: f64, g: f64) -> Arm {
    let zero = [0.0; 10].map(Affine::known);
    let b1 = body(
        "arm",
        None,
        JointKind::Revolute,
        Pose::IDENTITY,
        [0.0, 0.0, 1.0],
        Pose::IDENTITY,
        zero,
    );
    let point = known_inertia(m, [0.0; 3], [[0.0; 3]; 3]);
    let b2 = body(
        "slider",
        Some(0),
        JointKind::Prismatic,
        Pose::IDENTITY,
        [1.0, 0.0, 0.0],
        Pose::IDENTITY,
        point,
    );
    arm("polar_rp", [0.0, -g, 0.0], vec![b1, b2], vec![])
}

fn random_unit(rng: &mut ChaCha8Rng) -> [f64; 3] {
    loop {
        let v: Vector3<f64> = Vector3::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        );
        let n = v.norm();
        if n > 0.2 && n < 1.0 {
            let u = v / n;
            return [u.x, u.y, u.z];
        }
    }
}

fn random_pose(rng: &mut ChaCha8Rng, reach: f64) -> Pose {
    let xyz = [0; 3].map(|_| rng.random_range(-reach..reach));
    let rpy = [0; 3].map(|_| rng.random_range(-3.0..3.0));
    Pose::from_xyz_rpy(xyz, rpy)
}

/// A random physically consistent inertia about the centre of mass: principal moments from
/// non-negative second moments (so the triangle inequality holds), randomly rotated.
fn random_com_inertia(rng: &mut ChaCha8Rng, m: f64) -> [[f64; 3]; 3] {
    let l = [0; 3].map(|_| m * rng.random_range(0.001..0.05));
    let d = Matrix3::from_diagonal(&Vector3::new(l[1] + l[2], l[0] + l[2], l[0] + l[1]));
    let r = Pose::from_xyz_rpy([0.0; 3], [0; 3].map(|_| rng.random_range(-3.0..3.0))).rot;
    let r = Matrix3::from_fn(|i, j| r[i][j]);
    let i = r * d * r.transpose();
    [
        [i[(0, 0)], i[(0, 1)], i[(0, 2)]],
        [i[(1, 0)], i[(1, 1)], i[(1, 2)]],
        [i[(2, 0)], i[(2, 1)], i[(2, 2)]],
    ]
}

/// A random 3D arm with `n` bodies: random `pre`/`post` poses and axes, about one joint in four
/// prismatic, random consistent inertias (every other body's mass uncertain), random friction
/// (the first joint's viscous coefficient uncertain), armatures (joint 1's uncertain), joint
/// offsets, gravity `(0, 0, −9.81)`.
/// With `tree`, parents are random earlier bodies (or the base), so the arm branches.
pub fn random_arm(seed: u64, n: usize, tree: bool) -> Arm {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut bodies = Vec::with_capacity(n);
    let mut params = Vec::new();
    for i in 0..n {
        let parent = if i == 0 {
            None
        } else if tree {
            let k = rng.random_range(0..=i);
            if k == i {
                None
            } else {
                Some(k)
            }
        } else {
            Some(i - 1)
        };
        let kind = if rng.random_range(0..4) == 0 {
            JointKind::Prismatic
        } else {
            JointKind::Revolute
        };
        let m = rng.random_range(0.5..5.0);
        let c = [0; 3].map(|_| rng.random_range(-0.3..0.3));
        let i_com = random_com_inertia(&mut rng, m);
        let name = format!("body{i}");
        let inertia = if i % 2 == 1 {
            params.push(mass_param(&name, i, m));
            mass_param_inertia(params.len() - 1, c, i_com)
        } else {
            known_inertia(m, c, i_com)
        };
        let pre = random_pose(&mut rng, 0.5);
        let post = random_pose(&mut rng, 0.5);
        let mut b = body(
            &name,
            parent,
            kind,
            pre,
            random_unit(&mut rng),
            post,
            inertia,
        );
        b.offset = rng.random_range(-1.0..1.0);
        let fv = rng.random_range(0.0..2.0);
        b.viscous = if i == 0 {
            params.push(Param {
                name: format!("{name}_fv"),
                kind: ParamKind::Viscous { joint: i },
                nominal: fv,
                min: 0.0,
                max: 2.0 * fv,
            });
            Affine::param(params.len() - 1, 1.0)
        } else {
            Affine::known(fv)
        };
        b.coulomb = Affine::known(rng.random_range(0.0..1.0));
        // Armature without drawing from the rng, so the rest of the fixture stays as it was:
        // known on even joints, uncertain on joint 1, none on the other odd joints.
        let ia = 0.05 * (i + 1) as f64;
        b.armature = match i {
            1 => {
                params.push(Param {
                    name: format!("{name}_ia"),
                    kind: ParamKind::Armature { joint: i },
                    nominal: ia,
                    min: 0.5 * ia,
                    max: 1.5 * ia,
                });
                Affine::param(params.len() - 1, 1.0)
            }
            _ if i % 2 == 0 => Affine::known(ia),
            _ => Affine::known(0.0),
        };
        bodies.push(b);
    }
    arm(
        if tree { "random_tree" } else { "random_chain" },
        [0.0, 0.0, -9.81],
        bodies,
        params,
    )
}

/// The scaling-study chain (docs/performance.md): `n` revolute joints about their z axes,
/// standard DH links with a = 0.1 m, d = 0.05 m and twists alternating +π/2, −π/2 (so
/// consecutive axes alternate between perpendicular directions, as in most 6-7 DOF arms), every
/// link 1 kg with its centre of mass at (−0.05, 0, 0.01) in the link frame and inertia
/// diag(0.01, 0.02, 0.015) kg·m² about it; the last link's mass is the one uncertain parameter
/// (a payload), so the counts are those of a known arm plus a one-column regressor. Gravity −z.
pub fn dh_chain(n: usize) -> Arm {
    let c = [-0.05, 0.0, 0.01];
    let i_com = [[0.01, 0.0, 0.0], [0.0, 0.02, 0.0], [0.0, 0.0, 0.015]];
    let mut params = Vec::new();
    let bodies = (0..n)
        .map(|i| {
            let name = format!("link{}", i + 1);
            let inertia = if i + 1 == n {
                params.push(mass_param(&name, i, 1.0));
                mass_param_inertia(0, c, i_com)
            } else {
                known_inertia(1.0, c, i_com)
            };
            let alpha = if i % 2 == 0 {
                std::f64::consts::FRAC_PI_2
            } else {
                -std::f64::consts::FRAC_PI_2
            };
            let post = Pose::translation(0.1, 0.0, 0.05).compose(&Pose::rot_x(alpha));
            body(
                &name,
                i.checked_sub(1),
                JointKind::Revolute,
                Pose::IDENTITY,
                [0.0, 0.0, 1.0],
                post,
                inertia,
            )
        })
        .collect();
    let mut a = arm(&format!("dh_chain_{n}"), [0.0, 0.0, -9.81], bodies, params);
    a.region.q = vec![[-3.0, 3.0]; n];
    a
}

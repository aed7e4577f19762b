// The arm! macro expands a TOML description into the arm's dynamics module; the module is usable
// like the checked-in generated code (free functions, constants, the `Model` type).

use armgen::nalgebra::SVector;

armgen::arm! {
    /// The two-link test arm (a1 = 1 m, a2 = 0.7 m, point masses at the tips).
    pub mod two_link = "fixtures/two_link.toml";
}

fn main() {
    let (m1, m2, a1, a2) = (0.9, 2.1, 1.0, 0.7);
    let q2: f64 = 0.4;
    let q = SVector::<f64, { two_link::DOF }>::new(-0.3, q2);
    let theta = SVector::<f64, { two_link::PARAMS }>::new(m1, m2);
    let m = two_link::mass_matrix(&q, &theta);
    // Lewis, Dawson, Abdallah, Example 3.2.2.
    let m11 = (m1 + m2) * a1 * a1 + m2 * a2 * a2 + 2.0 * m2 * a1 * a2 * q2.cos();
    let m12 = m2 * a2 * a2 + m2 * a1 * a2 * q2.cos();
    assert!(
        (m[(0, 0)] - m11).abs() < 1e-12,
        "M11 = {} != {m11}",
        m[(0, 0)]
    );
    assert!(
        (m[(0, 1)] - m12).abs() < 1e-12,
        "M12 = {} != {m12}",
        m[(0, 1)]
    );
    assert!((m[(1, 1)] - m2 * a2 * a2).abs() < 1e-12);
    assert_eq!(two_link::JOINT_NAMES, ["joint1", "joint2"]);
}

//! Fixed-step integrators for closed-loop simulation of `x' = f(t, x)` on static vectors.

use nalgebra::SVector;

/// One classical Runge-Kutta (RK4) step of size `h`: local error O(h⁵).
pub fn rk4<const S: usize>(
    f: &mut impl FnMut(f64, &SVector<f64, S>) -> SVector<f64, S>,
    t: f64,
    x: &SVector<f64, S>,
    h: f64,
) -> SVector<f64, S> {
    let k1 = f(t, x);
    let k2 = f(t + 0.5 * h, &(x + k1 * (0.5 * h)));
    let k3 = f(t + 0.5 * h, &(x + k2 * (0.5 * h)));
    let k4 = f(t + h, &(x + k3 * h));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x' = −x from 1: x(1) = e⁻¹, RK4 with h = 0.01 is accurate to ~1e-10.
    #[test]
    fn rk4_decay() {
        let mut x = SVector::<f64, 1>::new(1.0);
        let mut f = |_t: f64, x: &SVector<f64, 1>| -x;
        for k in 0..100 {
            x = rk4(&mut f, k as f64 * 0.01, &x, 0.01);
        }
        assert!((x[0] - (-1.0f64).exp()).abs() < 1e-10);
    }
}

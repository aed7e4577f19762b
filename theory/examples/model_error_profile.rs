//! Times the model-error bounds of an arm (default: the bundled PUMA 560) at ε_θ = 0.05.
//! `cargo run --release -p armgen-theory --example model_error_profile [arm.toml]`
use armgen_certify::bounds::{model_error_bounds, region_box, ModelExprs, Options, ThetaRange};
use armgen_theory::model_error::theta_box;

fn main() {
    let path = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../generated/src/puma560/arm.toml"
        )
        .into()
    });
    let (arm, _) = armgen_gen::describe::load(std::path::Path::new(&path)).unwrap();
    let dynamics = armgen_gen::dynamics::derive(&arm);
    let theta_hat = arm.theta_nominal();
    let mut region = region_box(&arm.region, &arm.params, ThetaRange::Nominal);
    region.theta = theta_box(&arm, &theta_hat, 0.05);
    let t0 = std::time::Instant::now();
    let b = model_error_bounds(
        &ModelExprs::from(&dynamics),
        &region,
        &theta_hat,
        &Options::default(),
    )
    .unwrap();
    println!("total {:.2} s", t0.elapsed().as_secs_f64());
    for (name, x) in [
        ("beta_hat", &b.beta_hat),
        ("mu1", &b.mu1),
        ("nu_g", &b.nu_g),
        ("nu_c", &b.nu_c),
    ] {
        println!(
            "{name}: {:?} sampled {:?} boxes {} conv {}",
            x.certified, x.sampled, x.boxes_explored, x.converged
        );
    }
}

//! Writes the synthetic nanoindentation curves of `data/indentation/`.
//!
//! `cargo run --release --example synthetic_indentation`
//!
//! Eight curves with moduli `0.58 GPa + 0.054 GPa z_k` for fixed standard
//! normal draws `z_k` (the paper's 0.58 +- 0.054 GPa, n = 8), a spherical
//! tip of radius 25 um, maximum depths 1.0-1.35 um with residual depths of
//! 40 % of them, and noise of 0.2 % of the maximum load; the recipe of
//! `twotail::reference::synthetic_indentation_curve`. Depth in nm, load in
//! uN, the usual instrument export.

use std::fmt::Write;

fn main() -> std::io::Result<()> {
    let z = [0.43, -1.12, 0.87, -0.25, 1.51, -0.68, 0.05, -0.81];
    for (k, zk) in z.iter().enumerate() {
        let e = 0.58e9 + 0.054e9 * zk;
        let h_max = 1.0e-6 + 0.05e-6 * k as f64;
        let (h, p) = twotail::reference::synthetic_indentation_curve(
            e,
            25e-6,
            (h_max, 0.4 * h_max),
            2e-3,
            100 + k as u64,
        );
        let mut text = format!(
            "# SYNTHETIC curve {}: sample modulus {:.6e} Pa; made by examples/synthetic_indentation.rs\ntime_s,depth_nm,load_un\n",
            k + 1,
            e
        );
        for (i, (hi, pi)) in h.iter().zip(&p).enumerate() {
            let _ = writeln!(text, "{},{},{}", i as f64 * 0.5, hi * 1e9, pi * 1e6);
        }
        std::fs::write(format!("data/indentation/synthetic_{:02}.csv", k + 1), text)?;
    }
    Ok(())
}

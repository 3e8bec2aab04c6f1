//! Why still water "boils" at the paper's resolution: the shear stiffness of the initial
//! square lattice under the MPS pressure gradient, in a hydrostatic pressure field.
//!
//! One lattice column is moved down by `δ` (a shear of the lattice: its particle number
//! density changes only at second order, so the pressure solve does not push back), every
//! particle keeps the hydrostatic pressure of its position, and the net vertical
//! acceleration `−∇p/ρ − g` of a particle of that column is evaluated with
//! - the gradient of SPEC §2, `d/n0 Σ (p_j − p̂_i)(r_j − r_i) w / r²` with `p̂_i` the
//!   neighbourhood minimum, and
//! - the plain form with `p_i` in place of `p̂_i`.
//!
//! A negative slope (acceleration per unit `δ`, in `g / l0`) means the displaced column is
//! pushed further: the lattice is unstable to shear with growth rate `√(−slope · g / l0)`.
//!
//! `cargo run --release -p waveslice-mps --example lattice_shear`

use waveslice_mps::kernels::{lattice_n0, weight};

/// Net vertical acceleration (units of g) of the particle at the origin of column 0 when
/// that column is displaced downward by `delta` spacings.
fn acceleration(delta: f64, re: f64, minimum: bool) -> f64 {
    let n0 = lattice_n0(re);
    let reach = re.ceil() as i32;
    // Pressure ρ g (depth) with ρ g = 1 per spacing: p = −y + const.
    let pressure = |y: f64| 100.0 - y;
    let (yi, pi) = (-delta, pressure(-delta));
    let mut neighbours = Vec::new();
    for x in -reach..=reach {
        for y in -reach..=reach {
            let yj = f64::from(y) - if x == 0 { delta } else { 0.0 };
            let (dx, dy) = (f64::from(x), yj - yi);
            let r = dx.hypot(dy);
            if r > 0.0 && r < re {
                neighbours.push((dy, r, pressure(yj)));
            }
        }
    }
    let reference = if minimum { neighbours.iter().map(|&(_, _, p)| p).fold(pi, f64::min) } else { pi };
    let gradient: f64 =
        neighbours.iter().map(|&(dy, r, p)| (p - reference) * dy * weight(r, re) / (r * r)).sum();
    -(2.0 / n0) * gradient - 1.0
}

fn main() {
    let re = 2.1;
    let delta = 0.01;
    for (name, minimum) in [("neighbourhood minimum p̂_i (SPEC §2)", true), ("plain p_i", false)] {
        let slope = acceleration(delta, re, minimum) / delta;
        print!("{name:38}: d(accel)/d(delta) = {slope:+.4} g/l0");
        if slope < 0.0 {
            for l0 in [0.005, 0.01] {
                print!(", growth {:.0}/s at l0 = {} m", (-slope * 9.81 / l0).sqrt(), l0);
            }
        }
        println!();
    }
}

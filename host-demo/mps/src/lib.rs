//! 2D Moving Particle Semi-implicit (MPS) simulator: Koshizuka & Oka (1996), as fixed by
//! SPEC §2, producing the surface and splash frames the baker needs.
//!
//! The module tree follows one step of the method and its surroundings:
//!
//! - [`scene`]: the TOML scene file, validated before anything runs (pure data: every
//!   other module may depend on it, it depends on none of them).
//! - [`particles`]: particle kinds and arrays, the lattice, and the wall and water fills.
//! - [`boundaries`]: moving boundaries (piston stroke, inflow/outflow with recycling).
//! - [`geometry`]: a scene's particles at step 0 on the lattice, its boxes and boundaries.
//! - [`kernels`]: the weight function and the lattice constants `n0`, `λ`.
//! - [`neighbours`]: the cell-list neighbour search.
//! - [`neighbourhood`]: per-particle PND, neighbour vector and moment matrix.
//! - [`viscosity`]: the explicit viscosity and gravity of the prediction.
//! - [`collision`]: the collision model.
//! - [`surface`]: the free-surface test (the Dirichlet set of the pressure solve).
//! - [`source`]: the source term of the pressure Poisson equation (classic, stabilised).
//! - [`pressure`]: the pressure Poisson equation in CSR form and its PCG solver.
//! - [`coarse`]: the coarse level of the solver's two-level preconditioner.
//! - [`gradient`]: the pressure gradient (classic, corrected).
//! - [`damping`]: the particle-scale damping of the stabilised model.
//! - [`shifting`]: particle shifting.
//! - [`counters`]: the running totals of a run (collisions, escapes, Courant, iterations).
//! - [`solver`]: one time step (viscosity, gravity, collisions, PND, pressure, correction).
//! - [`guards`]: the stability guards and the run errors.
//! - [`io_error`]: the shared I/O error the scene and run errors carry.
//! - [`classify`]: eq. (4) of the paper and frame extraction.
//! - [`checkpoint`]: the versioned, CRC-checked checkpoint file a run resumes from.
//! - [`run`]: the driver with checkpoints, progress and the summary.
//! - [`validation`]: the physical cases that check the simulator (still tank, dam break,
//!   wavemaker, stability) and their reference data.
//!
//! Determinism: every quantity of a particle is computed from its own neighbour list in a
//! fixed order, and every reduction over particles uses fixed chunks summed in order, so a
//! scene gives the same frames on every run and every rayon thread count.
pub mod boundaries;
pub mod checkpoint;
pub mod classify;
pub mod coarse;
pub mod collision;
pub mod counters;
pub mod damping;
pub mod geometry;
pub mod gradient;
pub mod guards;
pub mod io_error;
pub mod kernels;
pub mod neighbourhood;
pub mod neighbours;
pub mod particles;
pub mod pressure;
pub mod run;
pub mod scene;
pub mod shifting;
pub mod solver;
pub mod source;
pub mod surface;
pub mod validation;
pub mod viscosity;

// The scene file's range error, shared with every settings table of the host crates.
pub use waveslice_range::{Given, RangeError};

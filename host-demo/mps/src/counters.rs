//! The running totals of a simulation: kept by the solver, saved in checkpoints, reported in
//! the run summary (a module of its own so that the checkpoint format does not depend on the
//! solver).

/// Running totals of a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Counters {
    /// Times the collision model fired (particle pairs, each counted once).
    pub collisions: u64,
    /// Water particles found outside the tank (summed over steps).
    pub escapes: u64,
    /// Pressure-solve iterations, summed.
    pub ppe_iterations: u64,
    /// Largest Courant number seen.
    pub max_courant: f64,
    /// Extra sub-steps taken (0 when every step was one sub-step).
    pub substeps: u64,
}

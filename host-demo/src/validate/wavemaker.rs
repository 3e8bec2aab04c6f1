//! Validation of the regular piston wavemaker (`[wavemaker]` scenes) against Biesel's
//! transfer function ([`theory`]).

pub mod theory;

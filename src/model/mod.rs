//! The contact itself: the six states, the measurement model, the moves
//! between contacts, the truth simulator, the paper's set-ups, the seeded
//! generator, and the 6×6 eigendecomposition the layers above read P with.

pub mod eigen;
pub mod measurement;
pub mod moves;
pub mod presets;
pub mod rng;
pub mod simulate;
pub mod state;

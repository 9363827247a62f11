//! contact-ekf: identifying how a grasped peg sits and touches a surface from
//! wrist force/torque readings alone, with an Extended Kalman Filter and a
//! random sequence of contacts (Chua et al., "Random execution of a set of
//! contacts to solve the grasping and contact uncertainties in robotic tasks",
//! Robotica 19, 2001).
//!
//! The core (everything but `wasm`) is plain Rust and never touches
//! JavaScript:
//!
//! - [`state`]: the six uncertainties `F, α, β, γ, y, z` and their units;
//! - [`model`]: the measurement model of eqs. (14)/(16) and its Jacobian;
//! - [`ekf`]: the filter of eqs. (1)–(5);
//! - [`filters`]: the iterated EKF, the UKF and the batch MAP estimate beside it;
//! - [`moves`]: Turn, Tilt, Reverse and the map between contacts (eq. 9);
//! - [`observability`]: determined states and dependencies from P (eqs. 6–8);
//! - [`strategy`]: the random strategy and scripted sequences;
//! - [`simulate`], [`presets`]: the truth simulator and the paper's set-ups;
//! - [`session`]: a run, contact by contact and sample by sample;
//! - [`scenario`]: the headless API, `run_scenario`;
//! - [`app`]: the app's controller, which decides everything the page shows;
//! - [`uncertainty`]: the 2σ ellipses and the α, β, γ ellipsoid of every stage;
//! - [`reproduction`]: the paper's printed numbers beside this implementation's;
//! - [`catalogue`]: the names, units, moves, settings and limits the page lists;
//! - [`draw`]: the traces, the P heatmap and the Monte Carlo histogram, with
//!   plotters on any backend (an HTML canvas in the app, SVG in the tests);
//! - [`error`]: the one error type.
//!
//! `wasm` (WebAssembly only) is the thin layer that speaks to JavaScript.

pub mod app;
pub mod catalogue;
pub mod consistency;
pub mod csv;
pub mod describe;
pub mod eigen;
pub mod ekf;
pub mod error;
pub mod explain;
pub mod filters;
pub mod model;
pub mod montecarlo;
pub mod moves;
pub mod observability;
pub mod plain;
pub mod presets;
pub mod print;
pub mod reproduction;
pub mod rng;
pub mod scenario;
pub mod session;
pub mod simulate;
pub mod state;
pub mod strategy;
pub mod uncertainty;

pub mod draw;
#[cfg(target_arch = "wasm32")]
pub mod wasm;

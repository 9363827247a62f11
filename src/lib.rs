//! contact-ekf: identifying how a grasped peg sits and touches a surface from
//! wrist force/torque readings alone, with an Extended Kalman Filter and a
//! random sequence of contacts (Chua et al., "Random execution of a set of
//! contacts to solve the grasping and contact uncertainties in robotic tasks",
//! Robotica 19, 2001).
//!
//! # Layers
//!
//! The crate is built in layers, lowest first. **Each layer imports only from
//! the layers below it**, and no two modules import each other, directly or
//! through others (`tests/layers.rs` reads every path of the code and fails
//! on an upward import or a cycle):
//!
//! 0. [`error`]: the one error type;
//! 1. [`model`]: the six states and their units, the measurement model of
//!    eqs. (14)/(16) and its Jacobian, the moves and the map between contacts
//!    (eq. 9), the truth simulator, the paper's set-ups, the seeded generator;
//! 2. [`filter`]: the EKF of eqs. (1)–(5), the iterated EKF, the UKF and the
//!    batch MAP estimate;
//! 3. [`analysis`]: observability from P (eqs. 6–8) and the filter's
//!    consistency (NEES, NIS);
//! 4. [`run`]: a session contact by contact, the strategies, the headless
//!    scenario, Monte Carlo batches, CSV and the plain values configs are
//!    read from;
//! 5. [`report`]: P printed as the paper prints it, descriptions, one
//!    sample's literal equations, the 2σ ellipses, the reproduction notes;
//! 6. [`draw`]: the traces and the P heatmap, with plotters on any backend
//!    (an HTML canvas in the app, SVG in the tests);
//! 7. [`app`]: the app's controller, which decides everything the page
//!    shows, and the catalogue the page lists;
//! 8. `wasm` (WebAssembly only): the thin layer that speaks to JavaScript.
//!
//! Everything below `wasm` is plain Rust and never touches JavaScript.
//!
//! # Features
//!
//! - `draw` (default): the charts ([`draw`], with plotters), the app's
//!   controller ([`app`]) and the WebAssembly binding. Without it
//!   (`default-features = false`) the crate is the estimation core, layers
//!   0 to 5, with no plotters.
//! - `cli`: the native command-line tool `contact-ekf` (rayon, clap,
//!   serde_json).

#![warn(missing_docs)]

pub mod error;

pub mod model;

pub mod filter;

pub mod analysis;

pub mod run;

pub mod report;

#[cfg(feature = "draw")]
pub mod draw;

#[cfg(feature = "draw")]
pub mod app;

#[cfg(all(target_arch = "wasm32", feature = "draw"))]
pub mod wasm;

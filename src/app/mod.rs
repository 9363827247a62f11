//! The app's controller, which decides everything the page shows, and the
//! catalogue of names, units and settings the page lists.

pub mod catalogue;
pub mod controller;

//! The app's controller, which decides everything the page shows, and the
//! catalogue of names, units and settings the page lists, with the one
//! table of settings it reads them from.

pub mod catalogue;
pub mod controller;
pub mod settings;

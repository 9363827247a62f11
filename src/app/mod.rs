//! The app's controller, which decides everything the page shows: the
//! controller itself, what it shows ([`snapshot`], [`log`]), the race of
//! filters ([`race`]) and the replays it rests on ([`replay`]), the one table
//! of settings ([`settings`]) and the catalogue of names, units and settings
//! the page lists ([`catalogue`]).

pub mod catalogue;
pub mod controller;
pub mod log;
pub mod race;
pub mod replay;
pub mod settings;
pub mod snapshot;

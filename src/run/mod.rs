//! A run of the method: the session contact by contact, the strategies that
//! choose the next contact, the headless scenario ([`scenario`]) with its
//! config ([`config`]) and result, Monte Carlo batches, and the CSV and plain values they read.

pub mod config;
pub mod csv;
pub mod montecarlo;
pub mod plain;
pub mod scenario;
pub mod session;
pub mod strategy;

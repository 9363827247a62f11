//! What an error covariance says: which states are determined and which
//! depend on one another (eqs. 6–8), and whether the filter is honest about
//! its errors (NEES and NIS).

pub mod consistency;
pub mod observability;
pub mod verdict;

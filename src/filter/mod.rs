//! The four estimators a contact's samples go through, one per file: the EKF
//! of eqs. (1)–(5) and its iterated form ([`ekf`]), the UKF ([`ukf`]) and
//! the batch MAP estimate ([`batch`]); what they share ([`estimate`],
//! [`linalg`]); and the choice among them ([`estimator`]).

pub mod batch;
pub mod ekf;
pub mod estimate;
pub mod estimator;
pub mod linalg;
pub mod ukf;

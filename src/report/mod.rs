//! What a run means, in numbers and words: P printed as the paper prints it,
//! the descriptions for screen readers, one sample's literal equations, the
//! 2σ ellipses of every stage, and the paper's numbers beside this
//! implementation's.

pub mod describe;
pub mod explain;
pub mod fit;
pub mod lesson;
pub mod paper;
pub mod print;
pub mod reproduction;
pub mod uncertainty;

//! Verdicts: every chart row validated with its own rig ([`validate`]), judged by the
//! sequential tests ([`decide`]), open judgements continued on importance-sampled cases
//! ([`tail`]).

pub mod decide;
pub mod tail;
pub mod validate;

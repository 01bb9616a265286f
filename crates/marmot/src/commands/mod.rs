//! One module per command; each turns its arguments into a [`crate::report::Report`].

pub mod agent;
pub mod batch;
pub mod check;
pub mod collective;
pub mod deploy;
pub mod formula;
pub mod journal;
pub mod new;
pub mod run;
pub mod translate;

//! One module per command; each turns its arguments into a [`crate::report::Report`].

pub mod batch;
pub mod check;
pub mod collective;
pub mod formula;
pub mod run;
pub mod translate;

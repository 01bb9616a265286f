//! The DFHOCP (4.17) of each agent and the solver that runs it online.

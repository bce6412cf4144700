//! # lmc-testkit
//!
//! What the tests of every lmc crate share, written once: machines with a known truth and the
//! helpers that judge a result against it. `tablegen synth` writes [`saturated`]'s machine as
//! a motor file, so users try the tools on the same machine the tests do.
//!
//! | module | content |
//! |---|---|
//! | [`saturated`] | the analytic saturated IPMSM (a co-energy, so reciprocal), its grids and sampler |
//! | [`pm270l8`] | the PM270L8 FEA flux-map motor of `data/flux-maps/pm270l8`, loaded once |
//! | [`judge`] | percentiles, relative excesses, the limits an operating point must meet |
//! | [`noise`] | seeded standard normal samples (measurement noise for noisy-map tests) |
//! | [`cli`] | the long flags of a `--help` text (README synopses are checked against them) |
#![forbid(unsafe_code)]

pub mod cli;
pub mod judge;
pub mod noise;
pub mod pm270l8;
pub mod saturated;

//! Integration tests of gvcover-plot: every figure, both formats, checked by content.
#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod animation;
mod chart;
mod common;
mod hyperbola;
mod loglog;
mod partition;
mod view3d;

//! The integration tests of gvcover-collide: every query against an independent closed form.

mod among;
mod cylinder;
mod step;
mod zone;

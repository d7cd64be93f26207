//! Integration tests of the mission crate: frames against an independent ellipsoid formula,
//! GeoJSON areas and their errors.

#![allow(missing_docs, unreachable_pub, clippy::unwrap_used)]

mod area;
mod checks;
mod frame;
mod kml_reader;

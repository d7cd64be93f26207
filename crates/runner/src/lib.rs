//! Scenario files and evaluation (stub).

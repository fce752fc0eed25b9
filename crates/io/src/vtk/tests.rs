//! VTK tests.

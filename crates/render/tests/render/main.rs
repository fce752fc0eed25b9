//! Integration tests of tetcloud-render, one binary: analytic anchors (seams), the
//! independent ray-marcher reference, compositing and threading invariants, reference images.

#![allow(missing_docs, clippy::unwrap_used)]

mod support;

mod compositing;
mod contours;
mod fast;
mod gaps;
mod images;
mod reference;
mod seams;

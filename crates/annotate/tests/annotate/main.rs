//! Integration tests of tetcloud-annotate, one binary: OCR of rendered annotations (what a
//! person reads), deterministic pixel checks, and inputs that must not panic.

#![allow(missing_docs, clippy::unwrap_used)]

#[path = "../support/scenes.rs"]
mod scenes;

mod ocr;
mod ocr_support;
mod pixels;
mod robust;

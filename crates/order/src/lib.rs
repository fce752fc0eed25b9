//! tetcloud-order (under construction).

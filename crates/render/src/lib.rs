//! tetcloud-render (under construction).

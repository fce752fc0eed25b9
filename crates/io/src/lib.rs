//! tetcloud-io (under construction).

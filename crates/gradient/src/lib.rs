//! tetcloud-gradient (under construction).

//! tetcloud-delaunay (under construction).

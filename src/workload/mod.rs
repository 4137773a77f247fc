//! Test and benchmark workloads: scene loading, the standard views and the four ray kinds.

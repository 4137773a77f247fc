//! Invariants of a built tree, checked by the tests after every build.

//! Tests of the ProMP / symmetrisation / REPS library (equations.md §H; issue 7 item 2).

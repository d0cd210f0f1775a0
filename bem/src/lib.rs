//! The BEM-MEL solver (DESIGN section 5). Not yet built: see issue 3.

//! The coupling of the BEM far field and the SPH near field (DESIGN section 6). Not yet built: see issue 5.

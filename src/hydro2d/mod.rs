//! Two-dimensional steady states of the density equation, bifurcating
//! branches and the hydrostatic binodal (issue 6; placeholder).

//! Inverse kinematics: the closed form for RPR arms ([`rpr`]) and, later, a numeric solver.

pub mod rpr;

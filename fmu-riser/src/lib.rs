//! riser_platform model (physics modules are added by issue 3).

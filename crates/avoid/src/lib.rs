//! avoid (being written).

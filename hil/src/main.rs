//! `hil`: the swarm-hil command line.
fn main() {}

//! `balance-sim`: command-line front of the simulators.

fn main() {
    println!("balance-sim {}", env!("CARGO_PKG_VERSION"));
}

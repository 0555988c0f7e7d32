//! forcechain command-line interface.

fn main() {
    println!("forcechain {}", env!("CARGO_PKG_VERSION"));
}

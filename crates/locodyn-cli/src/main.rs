//! The `locodyn` command line.
fn main() {
    println!("locodyn {}", locodyn::VERSION);
}

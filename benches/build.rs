//! Compiles the C floor (`csrc/floor.c`) on x86-64: each function carries its own target
//! attribute, so no `-m` flag is passed and the object runs on any x86-64 CPU (the Rust side
//! calls only the instruction sets the CPU has). `-ffp-contract=off`: every product and sum
//! is the one written, as in the Rust kernels.

fn main() {
    println!("cargo::rerun-if-changed=csrc/floor.c");
    if std::env::var("CARGO_CFG_TARGET_ARCH").as_deref() == Ok("x86_64") {
        cc::Build::new()
            .file("csrc/floor.c")
            .opt_level(3)
            .flag("-ffp-contract=off")
            .flag("-std=c11")
            .warnings(true)
            .compile("floor");
    }
}

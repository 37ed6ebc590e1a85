//! Tells the task whether it was built unoptimised (`cfg(unoptimised)`): then `validate`
//! runs itself again from a release build.

fn main() {
    println!("cargo::rustc-check-cfg=cfg(unoptimised)");
    if std::env::var("OPT_LEVEL").is_ok_and(|level| level == "0") {
        println!("cargo::rustc-cfg=unoptimised");
    }
}

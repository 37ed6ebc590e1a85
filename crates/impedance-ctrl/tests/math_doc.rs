//! The derivations are written once, in the repository's `docs/math.md`; the crate packages a
//! copy as its own `docs/math.md`, rendered as the `impedance_ctrl::math` documentation module
//! (a published crate cannot reach outside its directory). This test keeps the copy current.

use std::path::Path;

#[test]
fn packaged_math_is_the_repository_copy() {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let source = crate_dir.join("../../docs/math.md");
    let copy = crate_dir.join("docs/math.md");
    let copy_text = std::fs::read_to_string(&copy).expect("the packaged docs/math.md");
    // An unpacked crate (outside the repository) has only the copy: nothing to compare.
    if let Ok(source_text) = std::fs::read_to_string(&source) {
        assert!(
            source_text == copy_text,
            "crates/impedance-ctrl/docs/math.md differs from docs/math.md: edit docs/math.md, \
             then `cp docs/math.md crates/impedance-ctrl/docs/math.md`"
        );
    }
}

//! Two benchmarks timed interleaved: short rounds of each, alternating which goes first, and
//! the ratio of every round pair. Criterion times one benchmark after another, so on a shared
//! host the ratio of two of its medians also measures how the load changed in between; the
//! median of the round ratios does not. `cargo xtask bench` reports these ratios first.

use std::fmt::Write as _;
use std::time::Instant;

/// One benchmark's call, owning what it steps on.
pub type Call = Box<dyn FnMut()>;

/// The interleaved timing of `id` against `over`.
#[derive(Debug, Clone, PartialEq)]
pub struct Paired {
    /// The benchmark timed.
    pub id: String,
    /// The reference it is timed against.
    pub over: String,
    /// Rounds timed (after one of warm-up).
    pub rounds: usize,
    /// Calls of each side per round.
    pub calls_per_round: u32,
    /// The median over rounds of `id`'s round time over `over`'s.
    pub median_ratio: f64,
    /// `id`'s fastest round, ns per call.
    pub fastest_ns: f64,
    /// `over`'s fastest round, ns per call.
    pub over_fastest_ns: f64,
}

impl Paired {
    /// `call` against `reference`: after one round of each as warm-up, `rounds` rounds of
    /// `calls_per_round` calls of each (the first of a round alternates between them).
    ///
    /// # Panics
    /// If `rounds` or `calls_per_round` is zero.
    pub fn time(
        id: &str,
        call: &mut dyn FnMut(),
        over: &str,
        reference: &mut dyn FnMut(),
        rounds: usize,
        calls_per_round: u32,
    ) -> Self {
        assert!(rounds > 0 && calls_per_round > 0, "nothing to time");
        let time = |f: &mut dyn FnMut()| {
            let start = Instant::now();
            for _ in 0..calls_per_round {
                f();
            }
            start.elapsed().as_secs_f64() * 1e9 / f64::from(calls_per_round)
        };
        let _ = (time(call), time(reference));
        let (mut ratios, mut fastest) = (Vec::with_capacity(rounds), [f64::INFINITY; 2]);
        for round in 0..rounds {
            let (a, b) = if round % 2 == 0 {
                let a = time(call);
                (a, time(reference))
            } else {
                let b = time(reference);
                (time(call), b)
            };
            ratios.push(a / b);
            fastest = [fastest[0].min(a), fastest[1].min(b)];
        }
        ratios.sort_by(f64::total_cmp);
        Self {
            id: id.to_owned(),
            over: over.to_owned(),
            rounds,
            calls_per_round,
            median_ratio: ratios[rounds / 2],
            fastest_ns: fastest[0],
            over_fastest_ns: fastest[1],
        }
    }
}

/// `timings` as a JSON list of objects with the fields of [`Paired`] (what `cargo xtask
/// bench` reads).
pub fn to_json(timings: &[Paired]) -> String {
    let mut json = String::from("[");
    for (k, p) in timings.iter().enumerate() {
        if k > 0 {
            json.push(',');
        }
        write!(
            json,
            "{{\"id\":\"{}\",\"over\":\"{}\",\"rounds\":{},\"calls_per_round\":{},\
             \"median_ratio\":{},\"fastest_ns\":{},\"over_fastest_ns\":{}}}",
            p.id,
            p.over,
            p.rounds,
            p.calls_per_round,
            p.median_ratio,
            p.fastest_ns,
            p.over_fastest_ns
        )
        .expect("writing to a String");
    }
    json.push(']');
    json
}

/// Writes `timings` ([`to_json`]) to the file `BENCH_PAIRED_OUT` names, else prints them.
///
/// # Panics
/// If that file cannot be written.
pub fn write(timings: &[Paired]) {
    let json = to_json(timings);
    match std::env::var_os("BENCH_PAIRED_OUT") {
        Some(path) => std::fs::write(path, json).expect("BENCH_PAIRED_OUT is writable"),
        None => println!("{json}"),
    }
}

#[cfg(test)]
mod tests {
    use std::cell::RefCell;

    use super::*;

    #[test]
    fn rounds_alternate_which_side_goes_first() {
        let log = RefCell::new(String::new());
        let p = Paired::time(
            "a",
            &mut || log.borrow_mut().push('a'),
            "b",
            &mut || log.borrow_mut().push('b'),
            4,
            2,
        );
        // Warm-up (a then b), then rounds a b, b a, a b, b a.
        assert_eq!(
            log.into_inner(),
            "aabb".to_owned() + "aabb" + "bbaa" + "aabb" + "bbaa"
        );
        assert_eq!((p.rounds, p.calls_per_round), (4, 2));
        let json = to_json(&[p.clone(), p]);
        assert!(
            json.starts_with("[{\"id\":\"a\",\"over\":\"b\",\"rounds\":4,"),
            "{json}"
        );
        assert_eq!(json.matches("median_ratio").count(), 2);
    }
}

//! Property tests of the loader on hostile input: random text, RON-like
//! token soup, and mutations of real scenarios (bytes deleted, inserted,
//! replaced; numbers and quantities changed; spans duplicated). The loader must return `Ok` or a
//! `ScenarioError` with a message, never panic; whatever loads must
//! round-trip through its resolved form.

use proptest::prelude::*;
use sabo_scenario::{LoadOptions, load_str_with, to_ron_string};

/// A particle budget small enough that a mutation into a huge fill fails
/// fast in the debug profile.
fn options() -> LoadOptions {
    LoadOptions {
        max_particles: 5_000,
        ..LoadOptions::default()
    }
}

const EXAMPLE1: &str = include_str!("../../../../scenarios/example1-179-circles.ron");
const PATTERN_B: &str = include_str!("../../../../scenarios/example2-pattern-b.ron");
const PILE: &str = include_str!("../../../../scenarios/example2-natural-pile.ron");
const EVERY: &str = include_str!("data/every-variant.ron");

fn check(src: &str) {
    match load_str_with(src, "fuzz.ron", &options()) {
        Ok(l) => {
            let text = to_ron_string(&l.scenario);
            let again = load_str_with(&text, "resolved", &options()).expect("a loaded scenario's resolved form loads");
            assert_eq!(again.scenario, l.scenario);
        }
        Err(e) => {
            assert!(!e.diagnostics.is_empty());
            let msg = e.to_string();
            assert!(msg.starts_with("fuzz.ron"), "{msg}");
        }
    }
}

const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "\"",
    "Some(",
    "None",
    "true",
    "-",
    "1e999",
    "0",
    "-1",
    "NaN",
    "inf",
    "\"7 cm\"",
    "\"-7 cm\"",
    "\"0 m\"",
    "\"1e-300 m\"",
    "\"1e300 m\"",
    "\"5 kgf/cm^2\"",
    "\"9 deg\"",
    "radius:",
    "count:",
    "count: 4294967295",
    "fill:",
    "name:",
    "Lattice(",
    "Random(",
    "NaturalPile(",
    "Explicit(",
    "Circle(",
    "Ellipse(",
    "Gap(",
    "Pitch(",
    "/*",
    "*/",
    "//",
    "\n",
    "r#\"",
    "#![enable(implicit_some)]",
    "'",
    "\\",
    "é",
    "\u{0}",
];

fn mutate(src: &str, ops: &[(usize, usize, usize, u8)]) -> String {
    let mut s: Vec<char> = src.chars().collect();
    for &(kind, at, len, byte) in ops {
        if s.is_empty() {
            break;
        }
        let at = at % s.len();
        match kind % 6 {
            0 => {
                let end = (at + len % 40).min(s.len());
                s.drain(at..end);
            }
            1 => {
                let t = TOKENS[len % TOKENS.len()];
                for (k, c) in t.chars().enumerate() {
                    s.insert(at + k, c);
                }
            }
            2 => s[at] = (byte % 95 + 32) as char,
            3 => {
                // Replace a digit run with another number.
                if s[at].is_ascii_digit() {
                    let mut end = at;
                    while end < s.len() && s[end].is_ascii_digit() {
                        end += 1;
                    }
                    let repl: Vec<char> = ["0", "1", "999999", "1e9", "-3", "0.0001", "12345678901234567890"][len % 7]
                        .chars()
                        .collect();
                    s.splice(at..end, repl);
                }
            }
            4 => {
                // Give the next quantity string (`"7 cm"`) another number,
                // so values reach the range checks and the packings.
                if let Some(q) = s[at..].iter().position(|&c| c == '"') {
                    let start = at + q + 1;
                    let mut end = start;
                    while end < s.len() && (s[end].is_ascii_digit() || ".-+eE".contains(s[end])) {
                        end += 1;
                    }
                    let repl: Vec<char> = ["-1", "0", "1e-9", "1e9", "3.5", "1e300", "-0.0", "0.5", "250"][len % 9]
                        .chars()
                        .collect();
                    s.splice(start..end, repl);
                }
            }
            _ => {
                // Duplicate a span.
                let end = (at + len % 60).min(s.len());
                let copy: Vec<char> = s[at..end].to_vec();
                let to = (at + byte as usize) % s.len();
                s.splice(to..to, copy);
            }
        }
    }
    s.into_iter().collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    #[test]
    fn random_text_never_panics(s in "\\PC{0,200}") {
        check(&s);
    }

    #[test]
    fn token_soup_never_panics(toks in prop::collection::vec(0..TOKENS.len(), 0..60)) {
        let s: String = toks.iter().map(|&k| TOKENS[k]).collect::<Vec<_>>().join(" ");
        check(&s);
    }

    #[test]
    fn mutated_scenarios_never_panic(
        which in 0..4usize,
        ops in prop::collection::vec((0..6usize, any::<usize>(), any::<usize>(), any::<u8>()), 1..6),
    ) {
        let base = [EXAMPLE1, PATTERN_B, PILE, EVERY][which];
        check(&mutate(base, &ops));
    }
}

#[test]
fn pathological_nesting_is_an_error_not_a_crash() {
    for depth in [10, 200, 5000] {
        let s = format!("{}{}", "(".repeat(depth), ")".repeat(depth));
        check(&s);
        let s = format!("(name: \"x\", fill: {}{})", "[".repeat(depth), "]".repeat(depth));
        check(&s);
    }
}

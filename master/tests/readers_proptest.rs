//! Property tests of the readers that take untrusted text: the modelDescription reader
//! (`fmi2::description::ModelDescription::from_xml`) and the SSD reader
//! (`cosim::system::SystemFile::parse`) never panic, on arbitrary strings and on mutated valid
//! files (bit flips, truncation, insertion of XML tokens, deletion, duplication); and a valid
//! model description written with `to_xml` reads back equal, also with hostile strings and
//! extreme numbers in it.
//!
//! The runs are reproducible: a fixed RNG seed and algorithm, a fixed number of cases, and no
//! failure persistence files (a failure prints the minimal input; re-running gives the same).

use cosim::system::SystemFile;
use fmi2::description::{ModelDescription, VarKind};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, RngSeed};
use std::path::{Path, PathBuf};


include!("../../tests/support/fuzz_scale.rs");

fn config(cases: u32, seed: u64) -> Config {
    Config {
        cases: cases * fuzz_scale(),
        failure_persistence: None,
        rng_algorithm: RngAlgorithm::ChaCha,
        rng_seed: RngSeed::Fixed(seed),
        max_shrink_iters: 2048,
        ..Config::default()
    }
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// The model descriptions in the repository (modelDescription/*.xml) and the test FMU's.
fn descriptions() -> &'static [(String, String)] {
    static MD: std::sync::OnceLock<Vec<(String, String)>> = std::sync::OnceLock::new();
    MD.get_or_init(|| {
        let mut v = vec![];
        for name in ["dat_tensioner.xml", "riser_platform.xml"] {
            let p = root().join("modelDescription").join(name);
            v.push((name.to_string(), std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))));
        }
        use fmi2::Model;
        v.push(("oscillator".into(), oscillator::fmu::OscillatorFmu::model_description().to_xml()));
        v
    })
}

/// The system files in examples/ and examples/study/.
fn systems() -> &'static [(String, String)] {
    static SSD: std::sync::OnceLock<Vec<(String, String)>> = std::sync::OnceLock::new();
    SSD.get_or_init(|| {
        let mut v = vec![];
        for dir in [root().join("examples"), root().join("examples").join("study")] {
            let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
                .unwrap()
                .flatten()
                .map(|e| e.path())
                .filter(|p| p.extension().map(|e| e == "ssd").unwrap_or(false))
                .collect();
            files.sort();
            for p in files {
                v.push((p.display().to_string(), std::fs::read_to_string(&p).unwrap()));
            }
        }
        assert!(!v.is_empty(), "no examples/*.ssd");
        v
    })
}

/// Tokens that mutations insert: markup, entities, encodings, numbers at the edges.
const TOKENS: &[&str] = &[
    "<", ">", "</", "/>", "\"", "'", "&", "&amp;", "&lt;", "&#0;", "&#x10FFFF;", "&#1114112;", "&#xD800;", "&lol;", "&", "=", " ", "\t",
    "\n", "\r\n", "\0", "\u{feff}", "\u{fffe}", "é", "😀", "<![CDATA[", "]]>", "<?x y?>", "<!--", "-->", "<!DOCTYPE x [<!ENTITY a \"b\">]>",
    "<!ENTITY lol \"lol\">", "xmlns:a=\"urn:x\"", "xmlns=\"\"", "a:", ":", "valueReference=\"", "4294967296", "-1", "NaN", "inf", "1e999",
    "-0", "0x10", "<ScalarVariable name=\"v\" valueReference=\"0\"><Real/></ScalarVariable>", "<Real start=\"NaN\"/>", "<ModelVariables>",
    "</ModelVariables>", "<ssd:Component name=\"c\" source=\"/dev/zero\"/>", "<ssd:Connection/>", "source=\"", "name=\"..\"",
    "<ssd:ParameterBinding source=\"/dev/zero\"/>", "version=\"1.0\"", "fmiVersion=\"2.0\"",
];

/// Attribute values that replacements put in: numbers at the edges, other types, paths, names.
const VALUES: &[&str] = &[
    "", " ", "NaN", "inf", "-INF", "1e999", "-1", "0", "4294967295", "4294967296", "99999999999999999999", "2.0", "1.0", "3.0", "true",
    "false", "yes", "2", "0x1F", "1,5", "../../x", "/dev/zero", "/etc/passwd", "file:///etc/passwd", "..", "a b", "&amp;", "&lt;x&gt;",
    "\u{fffd}", "é", "input", "output", "parameter", "fixed", "tunable", "continuous", "calculatedParameter", "independent", "exact",
    "approx", "calculated", "org.riser-cosim.master", "iterated", "jacobi", "gauss-seidel", "riser tensioner", "x.y.z",
];

#[derive(Clone, Debug)]
enum Mutation {
    /// Replace the value of the attribute at or after (position mod len) with a value.
    ReplaceValue(usize, usize),
    /// Flip bit `bit` of the byte at (position mod len).
    Flip(usize, u8),
    /// Keep the first (position mod len) bytes.
    Truncate(usize),
    /// Insert a token.
    Insert(usize, usize),
    /// Insert raw bytes.
    InsertBytes(usize, Vec<u8>),
    /// Delete up to `n` bytes.
    Delete(usize, usize),
    /// Copy a range of up to `n` bytes to another position (repeats structure).
    Duplicate(usize, usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        6 => (any::<usize>(), 0..VALUES.len()).prop_map(|(p, v)| Mutation::ReplaceValue(p, v)),
        4 => (any::<usize>(), 0u8..8).prop_map(|(p, b)| Mutation::Flip(p, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        4 => (any::<usize>(), 0..TOKENS.len()).prop_map(|(p, t)| Mutation::Insert(p, t)),
        1 => (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..8)).prop_map(|(p, b)| Mutation::InsertBytes(p, b)),
        2 => (any::<usize>(), 1usize..64).prop_map(|(p, n)| Mutation::Delete(p, n)),
        1 => (any::<usize>(), 1usize..400, any::<usize>()).prop_map(|(p, n, q)| Mutation::Duplicate(p, n, q)),
    ]
}

/// The text after the mutations (bytes made valid UTF-8 again, as a reader of a file would
/// have to).
fn mutate(text: &str, ms: &[Mutation]) -> String {
    let mut b = text.as_bytes().to_vec();
    for m in ms {
        let at = |p: usize, len: usize| if len == 0 { 0 } else { p % (len + 1) };
        match m {
            Mutation::ReplaceValue(p, v) => {
                let from = at(*p, b.len());
                if let Some(q) = b[from..].windows(2).position(|w| w == b"=\"") {
                    let start = from + q + 2;
                    if let Some(len) = b[start..].iter().position(|&c| c == b'"') {
                        b.splice(start..start + len, VALUES[*v].bytes());
                    }
                }
            }
            Mutation::Flip(p, bit) if !b.is_empty() => {
                let i = p % b.len();
                b[i] ^= 1 << bit;
            }
            Mutation::Flip(..) => {}
            Mutation::Truncate(p) => {
                let n = at(*p, b.len());
                b.truncate(n);
            }
            Mutation::Insert(p, t) => {
                let i = at(*p, b.len());
                b.splice(i..i, TOKENS[*t].bytes());
            }
            Mutation::InsertBytes(p, bytes) => {
                let i = at(*p, b.len());
                b.splice(i..i, bytes.iter().copied());
            }
            Mutation::Delete(p, n) => {
                let i = at(*p, b.len());
                let j = (i + n).min(b.len());
                b.drain(i..j);
            }
            Mutation::Duplicate(p, n, q) => {
                let i = at(*p, b.len());
                let j = (i + n).min(b.len());
                let piece = b[i..j].to_vec();
                let k = at(*q, b.len());
                b.splice(k..k, piece);
            }
        }
    }
    String::from_utf8_lossy(&b).into_owned()
}

/// Everything a caller does with a description that parsed: the semantic checks, writing, and
/// reading the written text again (which must succeed: the writer must not produce a file the
/// reader refuses).
fn exercise_description(md: &ModelDescription) -> Result<(), TestCaseError> {
    let _ = md.check();
    let _ = md.variable("x");
    let text = md.to_xml();
    let again = ModelDescription::from_xml(&text);
    prop_assert!(again.is_ok(), "the written description does not read back: {:?}\n{}", again.err(), text);
    Ok(())
}

proptest! {
    #![proptest_config(config(256, 0x5eed_0001))]

    /// Arbitrary strings: an error or a description, never a panic.
    #[test]
    fn description_reader_survives_arbitrary_strings(s in any::<String>()) {
        if let Ok(md) = ModelDescription::from_xml(&s) {
            exercise_description(&md)?;
        }
    }

    /// Strings made of XML tokens only: more of them get past the tokenizer.
    #[test]
    fn description_reader_survives_token_soup(ts in proptest::collection::vec(0..TOKENS.len(), 0..64)) {
        let s: String = ts.iter().map(|&t| TOKENS[t]).collect();
        if let Ok(md) = ModelDescription::from_xml(&s) {
            exercise_description(&md)?;
        }
        let _ = SystemFile::parse(Path::new("soup.ssd"), &empty_base(), &s);
    }
}

proptest! {
    #![proptest_config(config(1024, 0x5eed_0002))]

    /// Mutated valid model descriptions: an error or a description, never a panic; what parses
    /// can be checked, written and read again.
    #[test]
    fn description_reader_survives_mutated_descriptions(which in 0..3usize, ms in proptest::collection::vec(mutation(), 1..8)) {
        let (_, text) = &descriptions()[which % descriptions().len()];
        let s = mutate(text, &ms);
        if let Ok(md) = ModelDescription::from_xml(&s) {
            exercise_description(&md)?;
        }
    }
}

/// A directory without files: relative parameter-binding sources in a mutated system resolve
/// against it and find nothing (the property is about parsing, not about reading files).
fn empty_base() -> PathBuf {
    static DIR: std::sync::OnceLock<tempfile::TempDir> = std::sync::OnceLock::new();
    DIR.get_or_init(|| tempfile::tempdir().unwrap()).path().to_path_buf()
}

proptest! {
    #![proptest_config(config(1024, 0x5eed_0003))]

    /// Mutated example system files: an error or a system, never a panic.
    #[test]
    fn ssd_reader_survives_mutated_examples(which in any::<usize>(), ms in proptest::collection::vec(mutation(), 1..8)) {
        let (name, text) = &systems()[which % systems().len()];
        let s = mutate(text, &ms);
        let file = PathBuf::from(name);
        if let Ok(sys) = SystemFile::parse(&file, &empty_base(), &s) {
            // what a caller looks at next
            let described: Vec<String> = sys.connections.iter().map(|c| c.describe()).collect();
            let _ = (sys.components.len(), described, &sys.settings);
        }
    }

    /// Arbitrary strings as system files.
    #[test]
    fn ssd_reader_survives_arbitrary_strings(s in any::<String>()) {
        let _ = SystemFile::parse(Path::new("any.ssd"), &empty_base(), &s);
    }
}

/// The unmutated files: each example system parses, and each repository description reads
/// back equal after writing.
#[test]
fn valid_inputs_parse_and_descriptions_round_trip() {
    for (name, text) in systems() {
        // relative references (FMUs, the plot description) resolve against the file's folder
        let base = Path::new(name).parent().map(Path::to_path_buf).unwrap_or_else(|| root().join("examples"));
        SystemFile::parse(Path::new(name), &base, text).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    for (name, text) in descriptions() {
        let md = ModelDescription::from_xml(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        let again = ModelDescription::from_xml(&md.to_xml()).unwrap_or_else(|e| panic!("{name} written: {e}"));
        assert_eq!(again, md, "{name}: the written description reads back different");
        // and writing is a fixed point
        assert_eq!(again.to_xml(), md.to_xml(), "{name}");
    }
}

/// Characters for hostile strings: markup and quotes, white space, non-ASCII, and what needs
/// escaping. Excluded: characters XML 1.0 cannot carry at all (NUL, most C0 controls, U+FFFE,
/// U+FFFF, lone surrogates are not `char`s anyway).
fn hostile_char() -> impl Strategy<Value = char> {
    prop_oneof![
        6 => proptest::char::range(' ', '~'),
        2 => proptest::sample::select(vec!['<', '>', '&', '"', '\'', ';', '#', ':', '=', '/']),
        1 => proptest::sample::select(vec![' ', '\t', '\n']),
        1 => proptest::sample::select(vec!['é', 'ß', '漢', '😀', '\u{a0}', '\u{2028}', '\u{85}', '\u{fffd}', '\u{10ffff}']),
    ]
}

fn hostile_string() -> impl Strategy<Value = String> {
    proptest::collection::vec(hostile_char(), 0..24).prop_map(|v| v.into_iter().collect())
}

/// Finite numbers of every magnitude (NaN is excluded: it is not equal to itself), and
/// infinities.
fn number() -> impl Strategy<Value = f64> {
    use proptest::num::f64 as F;
    prop_oneof![
        4 => F::NORMAL | F::SUBNORMAL | F::ZERO | F::POSITIVE | F::NEGATIVE,
        1 => proptest::sample::select(vec![0.0, -0.0, f64::MIN_POSITIVE, f64::MAX, f64::MIN, 5e-324, 1e15, 1e16, 0.1, 1.0 / 3.0, f64::INFINITY, f64::NEG_INFINITY]),
    ]
}

#[derive(Clone, Debug)]
struct Patch {
    strings: Vec<String>,
    numbers: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
    picks: Vec<usize>,
}

fn patch() -> impl Strategy<Value = Patch> {
    (
        proptest::collection::vec(hostile_string(), 12),
        proptest::collection::vec(number(), 12),
        proptest::collection::vec(any::<i32>(), 6),
        proptest::collection::vec(any::<bool>(), 6),
        proptest::collection::vec(any::<usize>(), 6),
    )
        .prop_map(|(strings, numbers, ints, bools, picks)| Patch { strings, numbers, ints, bools, picks })
}

/// A repository description with hostile strings and extreme numbers put into it.
fn patched(base: &ModelDescription, p: &Patch) -> ModelDescription {
    let mut md = base.clone();
    let s = |i: usize| p.strings[i].clone();
    md.model_name = s(0);
    md.description = Some(s(1));
    md.author = Some(s(2));
    md.guid = s(3);
    if let Some(de) = md.default_experiment.as_mut() {
        de.start_time = Some(p.numbers[0]);
        de.stop_time = Some(p.numbers[1]);
        de.step_size = Some(p.numbers[2]);
    }
    if let Some(u) = md.unit_definitions.first_mut() {
        u.name = s(4);
        if let Some(d) = u.display_units.first_mut() {
            d.factor = p.numbers[3];
            d.offset = p.numbers[4];
        }
    }
    let n = md.model_variables.len();
    for j in 0..4 {
        let v = &mut md.model_variables[p.picks[j] % n];
        v.name = s(5 + j);
        v.description = if p.bools[j] { Some(s(9 + j % 3)) } else { None };
        match &mut v.kind {
            VarKind::Real(a) => {
                a.start = Some(p.numbers[5 + j]);
                a.min = Some(p.numbers[9]);
                a.nominal = Some(p.numbers[10]);
                a.max = Some(p.numbers[11]);
            }
            VarKind::Integer(a) => {
                a.start = Some(p.ints[j]);
                a.min = Some(p.ints[4]);
                a.max = Some(p.ints[5]);
            }
            VarKind::Boolean(a) => a.start = Some(p.bools[4 + j % 2]),
            VarKind::String(a) => a.start = Some(s(11)),
            VarKind::Enumeration(a) => a.start = Some(p.ints[j]),
        }
    }
    md
}

proptest! {
    #![proptest_config(config(512, 0x5eed_0004))]

    /// Round trip: a valid description, with hostile strings and extreme numbers, written with
    /// to_xml and read again is equal.
    #[test]
    fn description_round_trips_with_hostile_values(which in 0..3usize, p in patch()) {
        let (_, text) = &descriptions()[which % descriptions().len()];
        let base = ModelDescription::from_xml(text).unwrap();
        let md = patched(&base, &p);
        let xml = md.to_xml();
        let again = ModelDescription::from_xml(&xml);
        prop_assert!(again.is_ok(), "does not read back: {:?}", again.err());
        let again = again.unwrap();
        prop_assert_eq!(&again, &md, "reads back different");
    }
}

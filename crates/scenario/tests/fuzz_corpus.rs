//! Every committed fuzz input (`fuzz/corpus/parse/`: the seeds below and what the fuzzer kept)
//! through the parser's properties, on stable, without libFuzzer.
//! `SCENARIO_WRITE_FUZZ_CORPUS=1 cargo test -p scenario --test fuzz_corpus` writes the seeds.

use std::path::PathBuf;

fn corpus() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus/parse")
}

/// The built-in scenarios and hand-made hostile texts.
fn seeds() -> Vec<(String, String)> {
    let mut out: Vec<(String, String)> = scenario::builtin_names()
        .iter()
        .map(|n| {
            let text = scenario::builtin_source(n).expect("a built-in's source");
            (format!("valid-{n}"), text.to_string())
        })
        .collect();
    let hostile = [
        ("empty", ""),
        ("unclosed-string", "name = \"x\nduration_s = 1"),
        ("huge-number", "name = \"x\"\nduration_s = 1e308\n"),
        ("nan", "name = \"x\"\nduration_s = nan\n"),
        (
            "deep-arrays",
            "x = [[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]",
        ),
        ("unknown-key", "name = \"x\"\nbogus = 1\n"),
        ("wrong-type", "name = 1\n"),
        (
            "uav-without-id",
            "name = \"x\"\n[[uav]]\nstart = [0.0, 0.0]\n",
        ),
        ("crlf", "name = \"x\"\r\nduration_s = 10.0\r\n"),
        ("unicode", "name = \"\u{1F681}\"\n# \u{0}\n"),
    ];
    out.extend(
        hostile
            .iter()
            .map(|(n, t)| (format!("hostile-{n}"), t.to_string())),
    );
    out
}

#[test]
fn committed_corpus_keeps_the_parser_properties() {
    if std::env::var_os("SCENARIO_WRITE_FUZZ_CORPUS").is_some() {
        std::fs::create_dir_all(corpus()).unwrap();
        for (name, text) in seeds() {
            std::fs::write(corpus().join(name), text).unwrap();
        }
    }
    let mut n = 0;
    for entry in std::fs::read_dir(corpus()).expect("the committed corpus") {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        if let Ok(text) = std::str::from_utf8(&bytes) {
            let result =
                std::panic::catch_unwind(|| scenario::fuzzing::check_parse_properties(text));
            assert!(result.is_ok(), "{} breaks a property", path.display());
        }
        n += 1;
    }
    assert!(n >= seeds().len(), "{n} corpus files");
    // The seeds themselves, whether or not they were written.
    for (name, text) in seeds() {
        let result = std::panic::catch_unwind(|| scenario::fuzzing::check_parse_properties(&text));
        assert!(result.is_ok(), "seed {name} breaks a property");
    }
}

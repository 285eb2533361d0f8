//! The normative grammar, the editor grammar, the lexer, the parser and
//! the monitor name the same keywords: `token::KEYWORDS` and its
//! statements, `token::STATEMENT_KEYWORDS`.

use std::collections::BTreeSet;

use rhino::source::SourceMap;
use rhino::syntax::token::{KEYWORDS, STATEMENT_KEYWORDS, Token, lex};

fn grammar_keywords() -> BTreeSet<String> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/rpl.ebnf")).unwrap();
    let mut out = BTreeSet::new();
    for (i, piece) in text.split('"').enumerate() {
        // Odd pieces are inside quotes; single letters are character classes.
        if i % 2 == 1 && piece.len() >= 2 && piece.chars().all(|c| c.is_ascii_uppercase()) {
            out.insert(piece.to_string());
        }
    }
    out
}

/// The first quoted keyword of each alternative of the grammar's
/// `statement` rule, in its order.
fn grammar_statements() -> Vec<String> {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/grammar/rpl.ebnf")).unwrap();
    let rule = |name: &str| -> String {
        let start = text.find(&format!("\n{name} ")).unwrap_or_else(|| panic!("no rule `{name}`")) + 1;
        let body = &text[start..];
        body[..body.find(';').unwrap()].split_once('=').unwrap().1.to_string()
    };
    rule("statement")
        .split('|')
        .map(|alt| {
            let alt = alt.trim();
            let first = rule(alt);
            first.split('"').nth(1).unwrap_or_else(|| panic!("`{alt}` starts with no keyword")).to_string()
        })
        .collect()
}

#[test]
fn the_statements_are_the_grammars_in_its_order() {
    assert_eq!(grammar_statements(), STATEMENT_KEYWORDS, "grammar/rpl.ebnf's `statement` against the lexer's list");
    for k in STATEMENT_KEYWORDS {
        assert!(KEYWORDS.contains(k), "{k}");
    }
    // The monitor's statements are the lexer's: `MOVES a b` is a program line.
    assert_eq!(rhino::monitor::STATEMENTS, STATEMENT_KEYWORDS);
}

/// Every statement keyword starts a statement for the parser, and no
/// other keyword does: a line of one is never "not a statement".
#[test]
fn the_parser_starts_a_statement_at_each_statement_keyword_only() {
    for k in KEYWORDS {
        let line = format!("{k} a b\n");
        let (file, _) = SourceMap::new().add("k.rpl", line.clone().into_bytes());
        let tokens = lex(file, &line);
        let (program, diags) = rhino::syntax::parse::parse(file, &tokens);
        let parsed = program.stmts.first().map(|s| s.kind.keyword());
        if STATEMENT_KEYWORDS.contains(k) {
            let unknown = diags.0.iter().any(|d| d.message.contains("is not a statement"));
            assert!(!unknown, "{k}: {:?}", diags.0);
            if diags.0.is_empty() {
                assert_eq!(parsed, Some(*k));
            }
        } else {
            assert!(parsed.is_none() && !diags.0.is_empty(), "{k} starts no statement");
        }
    }
}

#[test]
fn grammar_and_lexer_name_the_same_keywords() {
    let lexer: BTreeSet<String> = KEYWORDS.iter().map(|k| k.to_string()).collect();
    let grammar = grammar_keywords();
    let only_grammar: Vec<_> = grammar.difference(&lexer).collect();
    let only_lexer: Vec<_> = lexer.difference(&grammar).collect();
    assert!(
        only_grammar.is_empty() && only_lexer.is_empty(),
        "keywords only in grammar/rpl.ebnf: {only_grammar:?}; only in the lexer: {only_lexer:?}"
    );
}

#[test]
fn every_keyword_lexes_as_a_keyword_in_any_case() {
    for k in KEYWORDS {
        for spelling in [k.to_string(), k.to_ascii_lowercase(), format!("{}{}", &k[..1], k[1..].to_ascii_lowercase())] {
            let (file, _) = SourceMap::new().add("keyword.rpl", spelling.clone().into_bytes());
            let tokens = lex(file, &spelling);
            assert_eq!(tokens.len(), 1, "{spelling} lexes to {tokens:?}");
            assert!(
                !matches!(tokens[0].0, Token::Ident(_) | Token::Error),
                "{spelling} lexes as {:?}, not as a keyword",
                tokens[0].0
            );
            // The token names itself as the list spells it (in the
            // parser's "expected ..." messages).
            assert_eq!(tokens[0].0.to_string(), *k);
        }
    }
}

#[test]
fn a_name_that_starts_with_a_keyword_is_a_name() {
    let (file, _) = SourceMap::new().add("names.rpl", b"MOVEMENT ending".to_vec());
    let tokens = lex(file, "MOVEMENT ending");
    assert!(matches!(tokens[0].0, Token::Ident("MOVEMENT")));
    assert!(matches!(tokens[1].0, Token::Ident("ending")));
}

/// What the world file accepts as a frame name is what a program can say.
#[test]
fn a_name_is_one_name_token_and_nothing_else() {
    use rhino::syntax::token::is_name;
    for good in ["pin1", "_x", "MOVEMENT", "Hole_2"] {
        assert!(is_name(good), "{good}");
    }
    for bad in ["", "move", "MID", "1a", "a b", " a", "a;", "a:", "é", "a-b"] {
        assert!(!is_name(bad), "{bad:?}");
    }
}

/// The editor's TextMate grammar colours the same keywords (its `keyword`
/// and `mid` rules), so a new statement cannot be left uncoloured.
#[test]
fn the_editor_grammar_names_the_same_keywords() {
    let text =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/editors/syntaxes/rpl.tmLanguage.json")).unwrap();
    let grammar: serde_json::Value = serde_json::from_str(&text).unwrap();
    let words = |rule: &str| -> BTreeSet<String> {
        let pattern = grammar["repository"][rule]["match"].as_str().unwrap();
        let inner = pattern.trim_start_matches("(?i)\\b").trim_start_matches('(').split(')').next().unwrap();
        inner.split('|').map(|w| w.trim_end_matches("\\b").to_ascii_uppercase()).collect()
    };
    let statements: BTreeSet<String> = STATEMENT_KEYWORDS.iter().map(|k| k.to_string()).collect();
    assert_eq!(words("keyword"), statements, "the editor's statement keywords");
    let mut colored = words("keyword");
    colored.extend(words("mid"));
    let lexer: BTreeSet<String> = KEYWORDS.iter().map(|k| k.to_string()).collect();
    assert_eq!(colored, lexer);
}

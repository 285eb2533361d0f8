//! Names of frames and labels, shared by the stages from the parser on:
//! as written (for messages) and by key (for lookup: names ignore case).
//! What may be a name is the lexer's to say: [`crate::syntax::token::is_name`].

use crate::span::Span;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Name {
    pub text: String,
    pub key: String,
    pub span: Span,
}

impl Name {
    pub fn new(text: &str, span: Span) -> Self {
        Name { text: text.to_string(), key: key(text), span }
    }
}

/// The key a name is looked up by.
pub fn key(name: &str) -> String {
    name.to_ascii_lowercase()
}

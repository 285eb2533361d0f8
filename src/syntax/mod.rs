//! Text to AST: [`token::lex`] then [`parse::parse`].

pub mod ast;
mod diagnostics;
pub mod parse;
pub mod token;

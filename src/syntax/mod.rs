//! Text to AST: [`token::lex`] then [`parse::parse`].

pub mod ast;
pub mod parse;
pub mod token;

//! # soave-pdl: a subset of PDL2, COMAU's robot programming language
//!
//! The front half of the interpreter: a hand-written lexer ([`lexer`]), a recursive-descent
//! parser for the grammar of the project's subset specification, a checker ([`check`]) that
//! resolves every name and types every expression, and the loader of the variable file
//! ([`lsv`]). Diagnostics ([`diag`]) carry the codes C1–C18, L1–L4 and W1–W5 and render in the
//! compiler convention `file:line:col: error CODE: message`.
//!
//! ```
//! let src = "PROGRAM demo\nVAR n : INTEGER\nBEGIN\n  n := 2.5\nEND demo\n";
//! let out = soave_pdl::check("demo.pdl", src, &soave_pdl::Options::default());
//! assert_eq!(out.diagnostics.len(), 1);
//! assert_eq!(out.diagnostics[0].code, "C7");
//! assert_eq!((out.diagnostics[0].span.line, out.diagnostics[0].span.col), (4, 8));
//! ```
#![deny(missing_docs)]

pub mod arm;
pub mod ast;
pub mod check;
pub mod diag;
mod interp;
pub mod io;
pub mod lexer;
pub mod lsv;
pub mod output;
mod parser;
pub mod run;
pub mod sim;
pub mod tables;
pub mod types;

pub use check::Options;
pub use diag::{Diagnostic, Severity, Span};
pub use interp::run;
pub use run::{RunOptions, RunResult};

/// The result of [`check`]: the checked tree (when the `PROGRAM` line could be read) and every
/// diagnostic, errors first, then warnings, each group in source order.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The program, names resolved and expressions typed (valid for an interpreter only when
    /// there is no error).
    pub program: Option<ast::Program>,
    /// Every diagnostic.
    pub diagnostics: Vec<Diagnostic>,
}

impl Checked {
    /// Whether any diagnostic is an error.
    #[must_use]
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }
    /// The diagnostics in the compiler convention, with source lines and carets.
    #[must_use]
    pub fn render(&self, file: &str, source: &str) -> String {
        diag::render(file, source, &self.diagnostics)
    }
}

/// Lexes, parses and checks one program. `file_name` is used for the C15 rule (the program's
/// name must be the file's base name); pass a name without a stem (such as "") to skip it.
#[must_use]
pub fn check(file_name: &str, source: &str, options: &Options) -> Checked {
    let (tokens, mut diagnostics) = lexer::lex(source);
    let (program, parse_diags) = parser::parse(&tokens);
    diagnostics.extend(parse_diags);
    let mut program = program;
    if let Some(p) = &mut program {
        let stem = std::path::Path::new(file_name)
            .file_stem()
            .and_then(|s| s.to_str())
            .filter(|s| !s.is_empty());
        diagnostics.extend(check::check_program(p, stem, options));
    }
    diag::sort(&mut diagnostics);
    Checked {
        program,
        diagnostics,
    }
}

/// Checks a program and loads its variable file: the program's diagnostics, then the file's
/// (L1–L4), each list sorted. `arm_axes[k]` is the number of axes of arm k+1.
#[must_use]
pub fn check_with_vars(
    file_name: &str,
    source: &str,
    var_source: &str,
    arm_axes: &[usize],
    options: &Options,
) -> (Checked, Vec<lsv::Binding>, Vec<Diagnostic>) {
    let checked = check(file_name, source, options);
    let (file, mut vdiags) = lsv::parse(var_source);
    let mut bindings = Vec::new();
    if let Some(p) = &checked.program {
        let (b, d) = lsv::bind(&file, p, arm_axes);
        bindings = b;
        vdiags.extend(d);
    }
    diag::sort(&mut vdiags);
    (checked, bindings, vdiags)
}

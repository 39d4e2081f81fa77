//! Rust code generation: a dependency-free straight-line `fn` computing a matrix (or
//! vector) of expressions from named input arrays.
//!
//! The generated function has the form
//!
//! ```text
//! #[rustfmt::skip]                         // optional, see `RustFunction::rustfmt_skip`
//! #[allow(unused_variables, clippy::all, clippy::pedantic)]
//! pub fn NAME(q: &[f64; N], qd: &[f64; N], qdd: &[f64; N], y: &mut [[f64; COLS]; ROWS]) {
//!     let (t0, t1) = q[0].sin_cos();
//!     let t2 = ...;
//!     y[0][0] = ...;
//!     ...
//! }
//! ```
//!
//! with one input parameter `&[f64; LEN]` per [`RustFunction::input`] (in the order
//! given; a variable's slot is its position in the input's list), and one output
//! parameter: `&mut [[f64; COLS]; ROWS]` for [`RustFunction::output`] or
//! `&mut [f64; LEN]` for [`RustFunction::output_vector`]. Every output entry is
//! assigned. Temporaries come from [`Program`] (common-subexpression elimination): each
//! distinct subexpression, and each distinct `sin`/`cos` argument, is computed once.
//! Each statement is on one line, so the code reads well under `#[rustfmt::skip]`;
//! without that attribute rustfmt may re-wrap long lines but the code is still valid.

use super::arena::{self, FxMap, Node, Sym};
use super::cse::Program;
use super::print::{Printer, Style};

/// Why code could not be generated.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CodegenError {
    /// An output depends on a variable that is in no input array.
    #[error("variable `{0}` is used by the outputs but is not an element of any input")]
    UnboundVariable(String),
    /// An input array entry is not a variable.
    #[error("input `{input}` element {index} is not a variable")]
    NotAVariable {
        /// The input array.
        input: String,
        /// The element position.
        index: usize,
    },
    /// A variable appears in more than one input slot.
    #[error("variable `{0}` appears in more than one input slot")]
    DuplicateVariable(String),
    /// A function, input or output name is not a plain Rust identifier, is used twice,
    /// or clashes with the temporaries `t0, t1, ...`.
    #[error("`{0}` is not usable as a name here (must be a unique Rust identifier, not t<digits>)")]
    InvalidName(String),
    /// The output rows have different lengths, or no output was given.
    #[error("the output must be given, with rows of equal length")]
    BadOutput,
}

#[derive(Clone, Debug)]
enum Output {
    Matrix(Vec<Vec<Sym>>),
    Vector(Vec<Sym>),
}

/// Builder for a generated Rust function (see the module documentation for its form).
#[derive(Clone, Debug)]
pub struct RustFunction {
    name: String,
    doc: Option<String>,
    inputs: Vec<(String, Vec<Sym>)>,
    output: Option<(String, Output)>,
    rustfmt_skip: bool,
}

impl RustFunction {
    /// A function called `name` with no inputs or outputs yet, with `#[rustfmt::skip]`.
    pub fn new(name: &str) -> Self {
        RustFunction {
            name: name.to_string(),
            doc: None,
            inputs: Vec::new(),
            output: None,
            rustfmt_skip: true,
        }
    }

    /// Sets the doc comment of the generated function (one `///` line per line).
    pub fn doc(mut self, doc: &str) -> Self {
        self.doc = Some(doc.to_string());
        self
    }

    /// Adds the input parameter `name: &[f64; vars.len()]`; `vars[i]` is read as
    /// `name[i]`. Every entry must be a variable.
    pub fn input(mut self, name: &str, vars: &[Sym]) -> Self {
        self.inputs.push((name.to_string(), vars.to_vec()));
        self
    }

    /// Sets the output parameter `name: &mut [[f64; COLS]; ROWS]` receiving
    /// `rows[r][c]`.
    pub fn output(mut self, name: &str, rows: &[Vec<Sym>]) -> Self {
        self.output = Some((name.to_string(), Output::Matrix(rows.to_vec())));
        self
    }

    /// [`RustFunction::output`] from a `nalgebra` matrix (`Matrix3<Sym>`,
    /// `DMatrix<Sym>`, ...): `name[r][c]` receives `m[(r, c)]`.
    pub fn output_matrix<R, C, S>(self, name: &str, m: &nalgebra::Matrix<Sym, R, C, S>) -> Self
    where
        R: nalgebra::Dim,
        C: nalgebra::Dim,
        S: nalgebra::storage::Storage<Sym, R, C>,
    {
        let rows: Vec<Vec<Sym>> = (0..m.nrows())
            .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
            .collect();
        self.output(name, &rows)
    }

    /// Sets the output parameter `name: &mut [f64; LEN]` receiving `values[i]`.
    pub fn output_vector(mut self, name: &str, values: &[Sym]) -> Self {
        self.output = Some((name.to_string(), Output::Vector(values.to_vec())));
        self
    }

    /// Whether to put `#[rustfmt::skip]` on the function (default `true`).
    pub fn rustfmt_skip(mut self, skip: bool) -> Self {
        self.rustfmt_skip = skip;
        self
    }

    /// The output expressions in row-major order.
    fn flat_outputs(&self) -> Result<(String, Vec<Sym>, Option<usize>), CodegenError> {
        match &self.output {
            None => Err(CodegenError::BadOutput),
            Some((name, Output::Vector(v))) => Ok((name.clone(), v.clone(), None)),
            Some((name, Output::Matrix(rows))) => {
                let cols = rows.first().map_or(0, Vec::len);
                if rows.iter().any(|r| r.len() != cols) {
                    return Err(CodegenError::BadOutput);
                }
                Ok((name.clone(), rows.concat(), Some(cols)))
            }
        }
    }

    /// The straight-line program (after common-subexpression elimination) the
    /// generated function evaluates.
    pub fn program(&self) -> Result<Program, CodegenError> {
        let (_, outs, _) = self.flat_outputs()?;
        Ok(Program::new(&outs))
    }

    /// The Rust source of the function.
    pub fn generate(&self) -> Result<String, CodegenError> {
        let (out_name, outs, cols) = self.flat_outputs()?;
        let mut seen_names: Vec<&str> = Vec::new();
        let all_names = std::iter::once(self.name.as_str())
            .chain(self.inputs.iter().map(|i| i.0.as_str()))
            .chain(std::iter::once(out_name.as_str()));
        for n in all_names {
            if !is_identifier(n) || seen_names.contains(&n) {
                return Err(CodegenError::InvalidName(n.to_string()));
            }
            seen_names.push(n);
        }
        let program = Program::new(&outs);
        arena::with(|a| {
            // Input slots.
            let mut names: FxMap<u32, String> = FxMap::default();
            for (input, vars) in &self.inputs {
                for (index, &v) in vars.iter().enumerate() {
                    let id = a.id(v);
                    let Node::Var(n) = a.node(id) else {
                        return Err(CodegenError::NotAVariable {
                            input: input.clone(),
                            index,
                        });
                    };
                    if names.insert(id, format!("{input}[{index}]")).is_some() {
                        return Err(CodegenError::DuplicateVariable(a.name(*n).to_string()));
                    }
                }
            }
            for id in a.reachable(&program.outputs) {
                if let Node::Var(n) = a.node(id)
                    && !names.contains_key(&id)
                {
                    return Err(CodegenError::UnboundVariable(a.name(*n).to_string()));
                }
            }

            let mut src = String::new();
            if let Some(doc) = &self.doc {
                for line in doc.lines() {
                    if line.is_empty() {
                        src.push_str("///\n");
                    } else {
                        src.push_str(&format!("/// {line}\n"));
                    }
                }
            }
            if self.rustfmt_skip {
                src.push_str("#[rustfmt::skip]\n");
            }
            src.push_str("#[allow(unused_variables, clippy::all, clippy::pedantic)]\n");
            let mut params: Vec<String> = self
                .inputs
                .iter()
                .map(|(n, v)| format!("{n}: &[f64; {}]", v.len()))
                .collect();
            params.push(match cols {
                Some(c) => format!(
                    "{out_name}: &mut [[f64; {c}]; {}]",
                    outs.len().checked_div(c).unwrap_or(0)
                ),
                None => format!("{out_name}: &mut [f64; {}]", outs.len()),
            });
            src.push_str(&format!("pub fn {}({}) {{\n", self.name, params.join(", ")));

            let mut next = 0usize;
            for &id in &program.temps {
                if names.contains_key(&id) {
                    continue; // the second half of an emitted sin_cos pair
                }
                let p = Printer {
                    arena: a,
                    style: Style::Rust,
                    names: &names,
                };
                if let Some(&(s, c)) = program.sin_cos.get(&id) {
                    let (Node::Sin(x) | Node::Cos(x)) = a.node(id) else {
                        unreachable!("sin_cos pairs hold sin and cos nodes")
                    };
                    let arg = p.operand(*x, super::print::Prec::Atom);
                    let (ts, tc) = (format!("t{next}"), format!("t{}", next + 1));
                    next += 2;
                    src.push_str(&format!("    let ({ts}, {tc}) = {arg}.sin_cos();\n"));
                    names.insert(s, ts);
                    names.insert(c, tc);
                } else {
                    let rhs = p.render(id).0;
                    let t = format!("t{next}");
                    next += 1;
                    src.push_str(&format!("    let {t} = {rhs};\n"));
                    names.insert(id, t);
                }
            }
            let p = Printer {
                arena: a,
                style: Style::Rust,
                names: &names,
            };
            for (i, &o) in program.outputs.iter().enumerate() {
                let target = match cols {
                    Some(c) => format!("{out_name}[{}][{}]", i / c, i % c),
                    None => format!("{out_name}[{i}]"),
                };
                src.push_str(&format!("    {target} = {};\n", p.render(o).0));
            }
            src.push_str("}\n");
            Ok(src)
        })
    }
}

/// Whether `s` is a plain ASCII Rust identifier that is not a keyword, not `_` and not
/// a temporary name `t<digits>`.
fn is_identifier(s: &str) -> bool {
    const KEYWORDS: [&str; 52] = [
        "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn",
        "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref",
        "return", "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe",
        "use", "where", "while", "async", "await", "dyn", "abstract", "become", "box", "do",
        "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try",
        "gen",
    ];
    let mut chars = s.chars();
    let Some(first) = chars.next() else {
        return false;
    };
    let temp_like = s.len() > 1 && s.starts_with('t') && s[1..].chars().all(|c| c.is_ascii_digit());
    (first.is_ascii_alphabetic() || first == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !temp_like
        && !KEYWORDS.contains(&s)
        && s != "_"
}

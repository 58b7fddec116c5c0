//! DualSPHysics's command lines: one-dash options, `-name`, `-name:value` (a value may hold
//! further colons, `-rhopout:700:1300`), `-name <arg>` (the option takes the next argument,
//! `-dirdata dir`) and `-name:value <arg>` (`-partbegin:10 dir`), mixed with positional
//! arguments, as the tools' help texts (DualSPHysics 5.4 `doc/help/*_Help.out`) define them.
//! Option names match without regard to case (`-SaveResume`, `-saveresume`). Each tool lists
//! its options in a table of [`FlagSpec`]; an option that is not in the table, or that lacks
//! the value or argument its spec asks for, is an error naming the whole word and the tool.

use crate::error::{Error, Result};

/// What an option takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arity {
    /// Nothing: `-dbc`.
    Bare,
    /// A value after a colon, required: `-tmax:2`.
    Value,
    /// A value after a colon, optional: `-gpu`, `-gpu:1`, `-svres`, `-svres:0`.
    OptValue,
    /// The next argument: `-dirdata dir`.
    Next,
    /// A value after a colon and the next argument: `-partbegin:10 dir`.
    ValueNext,
    /// A value after a colon, optional, and the next argument: `-saveiso <file>`,
    /// `-saveiso:0.5 <file>`.
    OptValueNext,
}

/// One option of a tool.
#[derive(Debug, Clone, Copy)]
pub struct FlagSpec {
    /// The name as the help text spells it, without the dash.
    pub name: &'static str,
    pub arity: Arity,
}

/// Shorthand for a table of options.
pub const fn spec(name: &'static str, arity: Arity) -> FlagSpec {
    FlagSpec { name, arity }
}

/// One option as given: the spec's name, its value after the colon, its argument, and the
/// words as written (for messages).
#[derive(Debug, Clone, PartialEq)]
pub struct Flag {
    pub name: &'static str,
    pub value: Option<String>,
    pub arg: Option<String>,
    pub text: String,
}

impl Flag {
    /// The value, which the option's spec makes present (`Value`, `ValueNext`).
    pub fn value(&self) -> &str {
        self.value.as_deref().unwrap_or("")
    }
    /// The argument, which the option's spec makes present (`Next`, `ValueNext`).
    pub fn arg(&self) -> &str {
        self.arg.as_deref().unwrap_or("")
    }
    /// An error about this option of `tool`.
    pub fn error(&self, tool: &str, msg: impl std::fmt::Display) -> Error {
        Error::Run(format!("{tool}: option '{}': {msg}", self.text))
    }
    /// An error: this option of `tool` does what sphyrna does not (`what`, when given, says
    /// what that is).
    pub fn unsupported(&self, tool: &str, what: &str) -> Error {
        let what = if what.is_empty() {
            String::new()
        } else {
            format!("{what} ")
        };
        self.error(tool, format!("{what}is not supported by sphyrna"))
    }
    /// Refuses the option unless its value is `ok`, the one that changes nothing.
    pub fn only(&self, tool: &str, ok: &str, what: &str) -> Result<()> {
        if self.value().trim() == ok {
            Ok(())
        } else {
            Err(self.unsupported(tool, what))
        }
    }
    /// The value as a number.
    pub fn number<T: std::str::FromStr>(&self, tool: &str) -> Result<T> {
        self.value()
            .trim()
            .parse()
            .map_err(|_| self.error(tool, format!("'{}' is not a number", self.value())))
    }
    /// The value split at its colons into numbers: `-rhopout:700:1300`.
    pub fn numbers(&self, tool: &str, count: usize) -> Result<Vec<f64>> {
        let v: Vec<f64> = self
            .value()
            .split(':')
            .map(|s| s.trim().parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                self.error(tool, format!("'{}' is not a list of numbers", self.value()))
            })?;
        if v.len() != count {
            return Err(self.error(tool, format!("expected {count} numbers separated by ':'")));
        }
        Ok(v)
    }
    /// A 0/1 switch whose value is optional (`-svres` means 1).
    pub fn switch(&self, tool: &str) -> Result<bool> {
        match self.value.as_deref().map(str::trim) {
            None | Some("1") => Ok(true),
            Some("0") => Ok(false),
            Some(v) => Err(self.error(tool, format!("'{v}' is not 0 or 1"))),
        }
    }
}

/// A parsed command line: the options in the order given, and the positional arguments.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CommandLine {
    pub flags: Vec<Flag>,
    pub positional: Vec<String>,
}

impl CommandLine {
    /// The last occurrence of option `name`.
    pub fn last(&self, name: &str) -> Option<&Flag> {
        self.flags.iter().rev().find(|f| f.name == name)
    }
    /// Whether option `name` was given.
    pub fn has(&self, name: &str) -> bool {
        self.last(name).is_some()
    }
}

/// Whether a word is an option: a dash followed by a letter (`-1.5` is a value).
fn is_option(word: &str) -> bool {
    let mut c = word.chars();
    c.next() == Some('-') && c.next().is_some_and(|c| c.is_ascii_alphabetic())
}

/// Parses `args` (the words after the program name) of `tool` against its table.
pub fn parse(tool: &str, specs: &[FlagSpec], args: &[String]) -> Result<CommandLine> {
    let mut cl = CommandLine::default();
    let mut i = 0;
    while i < args.len() {
        let word = &args[i];
        i += 1;
        if !is_option(word) {
            cl.positional.push(word.clone());
            continue;
        }
        let body = &word[1..];
        let (name, value) = match body.split_once(':') {
            Some((n, v)) => (n, Some(v.to_string())),
            None => (body, None),
        };
        let Some(s) = specs.iter().find(|s| s.name.eq_ignore_ascii_case(name)) else {
            return Err(Error::Run(format!(
                "{tool}: option '{word}' is not known to {tool} (or not supported by sphyrna's {tool}); run it with -h for its options"
            )));
        };
        let mut flag = Flag {
            name: s.name,
            value,
            arg: None,
            text: word.clone(),
        };
        let bad = |msg: &str| Err(Error::Run(format!("{tool}: option '{word}': {msg}")));
        match s.arity {
            Arity::Bare if flag.value.is_some() => return bad("takes no value"),
            Arity::Value | Arity::ValueNext if flag.value.as_deref().is_none_or(str::is_empty) => {
                return bad(&format!("needs a value: -{}:<value>", s.name));
            }
            Arity::Next if flag.value.is_some() => {
                return bad(&format!("takes an argument: -{} <arg>", s.name));
            }
            _ => {}
        }
        if matches!(
            s.arity,
            Arity::Next | Arity::ValueNext | Arity::OptValueNext
        ) {
            match args.get(i) {
                Some(a) if !is_option(a) => {
                    flag.text = format!("{word} {a}");
                    flag.arg = Some(a.clone());
                    i += 1;
                }
                _ => return bad(&format!("needs an argument: -{} <arg>", s.name)),
            }
        }
        cl.flags.push(flag);
    }
    Ok(cl)
}

/// A DualSPHysics selection list, `-onlytype:-all,+fluid` or `-vars:-all,vel,press`: words
/// separated by commas, each with `+` (or no sign) to include and `-` to exclude, applied in
/// order to `start`, the tool's preselection; `all` stands for every name of `names`. An
/// unknown word is an error naming it.
pub fn selection(
    tool: &str,
    flag: &Flag,
    names: &[&'static str],
    start: &[&'static str],
) -> Result<Vec<&'static str>> {
    let mut on: Vec<&'static str> = start.to_vec();
    for w in flag
        .value()
        .split(',')
        .map(str::trim)
        .filter(|w| !w.is_empty())
    {
        let (add, word) = match w.as_bytes()[0] {
            b'+' => (true, &w[1..]),
            b'-' => (false, &w[1..]),
            _ => (true, w),
        };
        let word = word.to_ascii_lowercase();
        let set: Vec<&'static str> = if word == "all" {
            names.to_vec()
        } else {
            match names.iter().find(|n| **n == word) {
                Some(n) => vec![*n],
                None => {
                    return Err(flag.error(
                        tool,
                        format!(
                            "'{w}' is not one of all, {} (or not supported by sphyrna's {tool})",
                            names.join(", ")
                        ),
                    ));
                }
            }
        };
        for n in set {
            on.retain(|o| *o != n);
            if add {
                on.push(n);
            }
        }
    }
    Ok(on)
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPECS: &[FlagSpec] = &[
        spec("dbc", Arity::Bare),
        spec("tmax", Arity::Value),
        spec("gpu", Arity::OptValue),
        spec("dirdata", Arity::Next),
        spec("partbegin", Arity::ValueNext),
        spec("SaveResume", Arity::Next),
    ];

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn options_values_arguments_and_positionals() {
        let cl = parse(
            "T",
            SPECS,
            &words("case out -dbc -tmax:0.5 -gpu -GPU:1 -dirdata d -partbegin:7 dir -saveresume r"),
        )
        .unwrap();
        assert_eq!(cl.positional, ["case", "out"]);
        let names: Vec<&str> = cl.flags.iter().map(|f| f.name).collect();
        assert_eq!(
            names,
            [
                "dbc",
                "tmax",
                "gpu",
                "gpu",
                "dirdata",
                "partbegin",
                "SaveResume"
            ]
        );
        assert_eq!(cl.last("tmax").unwrap().number::<f64>("T").unwrap(), 0.5);
        assert_eq!(cl.last("gpu").unwrap().value(), "1");
        assert_eq!(cl.last("dirdata").unwrap().arg(), "d");
        let pb = cl.last("partbegin").unwrap();
        assert_eq!((pb.value(), pb.arg()), ("7", "dir"));
        assert_eq!(cl.last("SaveResume").unwrap().arg(), "r");
    }

    #[test]
    fn faults_name_the_whole_word_and_the_tool() {
        let err = |s: &str| parse("Tool", SPECS, &words(s)).unwrap_err().to_string();
        assert!(err("-tmax:0.02 -nope:3").contains("'-nope:3' is not known to Tool"));
        assert!(err("-tmax").contains("'-tmax': needs a value"));
        assert!(err("-dbc:1").contains("'-dbc:1': takes no value"));
        assert!(err("-dirdata").contains("needs an argument"));
        assert!(err("-dirdata -dbc").contains("needs an argument"));
        assert!(err("-dirdata:x y").contains("takes an argument"));
    }

    #[test]
    fn negative_numbers_are_values_not_options() {
        let cl = parse("T", SPECS, &words("-1.5 x")).unwrap();
        assert_eq!(cl.positional, ["-1.5", "x"]);
    }

    #[test]
    fn selection_lists_apply_in_order() {
        let names = ["bound", "fixed", "fluid"];
        let f = |v: &str| Flag {
            name: "onlytype",
            value: Some(v.into()),
            arg: None,
            text: format!("-onlytype:{v}"),
        };
        let sel = |v: &str| selection("T", &f(v), &names, &names).unwrap();
        assert_eq!(sel("-all,+fluid"), ["fluid"]);
        assert_eq!(sel("-all,fluid"), ["fluid"]);
        assert_eq!(sel("-bound"), ["fixed", "fluid"]);
        let e = selection("T", &f("-all,+gas"), &names, &names).unwrap_err();
        assert!(e.to_string().contains("'+gas' is not one of all, bound"));
    }
}

//! Text taken from files, made safe to print in a one-line message.
//!
//! A name inside a model (a mesh, material, node or URI) is untrusted: a newline in it would
//! forge a second `error:` line, an escape sequence would reach the terminal, and a megabyte
//! name would make a megabyte line. [`quoted`] is the one helper every message uses for such
//! text; [`one_line`] is the last guard on a whole message before it is printed.

/// How many characters of a file-derived name a message quotes before cutting it with "…".
pub const MAX_QUOTED_CHARS: usize = 64;

/// Whether `c` must not reach a terminal as it is: control characters (C0, DEL, C1, which
/// include newlines and the escape that starts ANSI and OSC sequences), line and paragraph
/// separators, and the bidirectional overrides that make text read differently than it is.
fn unsafe_char(c: char) -> bool {
    c.is_control()
        || matches!(c, '\u{2028}' | '\u{2029}' | '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
}

fn push_escaped(out: &mut String, c: char) {
    match c {
        '\n' => out.push_str("\\n"),
        '\r' => out.push_str("\\r"),
        '\t' => out.push_str("\\t"),
        c if unsafe_char(c) => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
        c => out.push(c),
    }
}

/// `text` with every unsafe character escaped (`\n`, `\u{1b}`), whatever its length.
pub fn one_line(text: &str) -> String {
    if !text.chars().any(unsafe_char) {
        return text.to_owned();
    }
    let mut out = String::with_capacity(text.len() + 8);
    text.chars().for_each(|c| push_escaped(&mut out, c));
    out
}

/// A name from a file, for a message: escaped as [`one_line`] does and cut after
/// [`MAX_QUOTED_CHARS`] characters with "…".
pub fn quoted(name: &str) -> String {
    let mut out = String::with_capacity(name.len().min(4 * MAX_QUOTED_CHARS) + 4);
    let mut chars = name.chars();
    for c in chars.by_ref().take(MAX_QUOTED_CHARS) {
        push_escaped(&mut out, c);
    }
    if chars.next().is_some() {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped_and_long_names_cut() {
        assert_eq!(quoted("brick wall"), "brick wall");
        assert_eq!(
            quoted("a\nerror: forged\r\t\u{1b}]0;title\u{7}\u{9b}"),
            "a\\nerror: forged\\r\\t\\u{1b}]0;title\\u{7}\\u{9b}"
        );
        assert_eq!(quoted("\u{202E}gnp.exe"), "\\u{202e}gnp.exe");
        let long = "é".repeat(1_000_000);
        let q = quoted(&long);
        assert_eq!(q.chars().count(), MAX_QUOTED_CHARS + 1);
        assert!(q.ends_with('…'));
        assert_eq!(
            quoted(&"x".repeat(MAX_QUOTED_CHARS)),
            "x".repeat(MAX_QUOTED_CHARS)
        );
        assert_eq!(one_line("line 1\nline 2"), "line 1\\nline 2");
        assert_eq!(one_line(&long), long);
    }
}

//! The structured naming convention of FMI 2.0.4 section 2.2.9:
//!
//! ```text
//! name            = identifier | "der(" identifier ["," unsignedInteger ] ")"
//! identifier      = B-name [ arrayIndices ] {"." B-name [ arrayIndices ] }
//! B-name          = nondigit { digit | nondigit } | Q-name
//! nondigit        = "_" | "a".."z" | "A".."Z"
//! Q-name          = "'" ( Q-char | escape ) { Q-char | escape } "'"
//! Q-char          = nondigit | digit | one of !#$%&()*+,-./:;<>=?@[]^{}|~ and space
//! escape          = "\'" | "\"" | "\?" | "\\" | "\a" | "\b" | "\f" | "\n" | "\r" | "\t" | "\v"
//! arrayIndices    = "[" unsignedInteger {"," unsignedInteger} "]"
//! unsignedInteger = digit { digit }
//! ```

/// Checks `name` against the grammar; the error says what is wrong and at which character.
pub fn check_structured_name(name: &str) -> Result<(), String> {
    let chars: Vec<char> = name.chars().collect();
    let mut p = Cursor {
        chars: &chars,
        pos: 0,
    };
    if let Some(rest) = name.strip_prefix("der(") {
        if !rest.is_empty() {
            p.pos = 4;
            p.identifier()?;
            if p.eat(',') {
                p.unsigned_integer()?;
            }
            p.expect(')')?;
            return p.end();
        }
    }
    p.identifier()?;
    p.end()
}

struct Cursor<'a> {
    chars: &'a [char],
    pos: usize,
}

impl Cursor<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.pos).copied()
    }

    fn eat(&mut self, c: char) -> bool {
        let hit = self.peek() == Some(c);
        if hit {
            self.pos += 1;
        }
        hit
    }

    fn fail<T>(&self, what: &str) -> Result<T, String> {
        match self.peek() {
            Some(c) => Err(format!(
                "{what} expected at character {} (found {c:?})",
                self.pos + 1
            )),
            None => Err(format!(
                "{what} expected at character {} (found the end of the name)",
                self.pos + 1
            )),
        }
    }

    fn expect(&mut self, c: char) -> Result<(), String> {
        if self.eat(c) {
            Ok(())
        } else {
            self.fail(&format!("{c:?}"))
        }
    }

    fn end(&self) -> Result<(), String> {
        if self.pos == self.chars.len() {
            Ok(())
        } else {
            self.fail("end of name")
        }
    }

    fn identifier(&mut self) -> Result<(), String> {
        loop {
            self.b_name()?;
            if self.peek() == Some('[') {
                self.array_indices()?;
            }
            if !self.eat('.') {
                return Ok(());
            }
        }
    }

    fn b_name(&mut self) -> Result<(), String> {
        match self.peek() {
            Some('\'') => self.q_name(),
            Some(c) if is_nondigit(c) => {
                while self
                    .peek()
                    .is_some_and(|c| is_nondigit(c) || c.is_ascii_digit())
                {
                    self.pos += 1;
                }
                Ok(())
            }
            _ => self.fail("a name (letter, '_' or a quoted name)"),
        }
    }

    fn q_name(&mut self) -> Result<(), String> {
        self.expect('\'')?;
        let start = self.pos;
        loop {
            match self.peek() {
                Some('\'') if self.pos > start => {
                    self.pos += 1;
                    return Ok(());
                }
                Some('\\') => {
                    self.pos += 1;
                    match self.peek() {
                        Some('\'' | '"' | '?' | '\\' | 'a' | 'b' | 'f' | 'n' | 'r' | 't' | 'v') => {
                            self.pos += 1
                        }
                        _ => {
                            return self
                                .fail("an escape (\\' \\\" \\? \\\\ \\a \\b \\f \\n \\r \\t \\v)")
                        }
                    }
                }
                Some(c) if is_q_char(c) => self.pos += 1,
                _ => return self.fail("a quoted-name character or the closing quote"),
            }
        }
    }

    fn array_indices(&mut self) -> Result<(), String> {
        self.expect('[')?;
        loop {
            self.unsigned_integer()?;
            if !self.eat(',') {
                return self.expect(']');
            }
        }
    }

    fn unsigned_integer(&mut self) -> Result<(), String> {
        if !self.peek().is_some_and(|c| c.is_ascii_digit()) {
            return self.fail("a digit");
        }
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.pos += 1;
        }
        Ok(())
    }
}

fn is_nondigit(c: char) -> bool {
    c == '_' || c.is_ascii_alphabetic()
}

fn is_q_char(c: char) -> bool {
    is_nondigit(c) || c.is_ascii_digit() || "!#$%&()*+,-./:;<>=?@[]^{}|~ ".contains(c)
}

#[cfg(test)]
mod tests {
    use super::check_structured_name as check;

    #[test]
    fn accepts_the_standard_forms() {
        for name in [
            "x",
            "_x1",
            "wing.semi_span",
            "Fx[1,12]",
            "a.b[3].c",
            "der(x)",
            "der(a.b[2],2)",
            "'quoted name'",
            "a.'b c'[1]",
            "'it\\'s'",
        ] {
            assert_eq!(check(name), Ok(()), "{name}");
        }
    }

    #[test]
    fn rejects_malformed_names() {
        for name in [
            "",
            "1x",
            "a..b",
            "a.",
            "Fx[1,]",
            "Fx[]",
            "Fx[1, 2]",
            "a b",
            "der(x",
            "der()",
            "der(x,)",
            "''",
            "'abc",
            "x[1]y",
            "a-b",
            "der(der(x))",
        ] {
            assert!(check(name).is_err(), "{name:?} must be rejected");
        }
    }
}

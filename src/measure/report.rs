//! The one table writer of every measurement's Markdown: columns with their alignment, rows
//! of cells, checked to match.

/// A column: its heading, left-aligned (text) or right-aligned (numbers).
#[derive(Clone, Copy, Debug)]
pub enum Col<'a> {
    /// Left-aligned.
    L(&'a str),
    /// Right-aligned.
    R(&'a str),
}

/// A Markdown table being filled.
#[derive(Clone, Debug, Default)]
pub struct Table {
    head: Vec<(String, bool)>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with `columns`.
    pub fn new(columns: &[Col<'_>]) -> Self {
        let head = columns
            .iter()
            .map(|c| match c {
                Col::L(name) => (name.to_string(), false),
                Col::R(name) => (name.to_string(), true),
            })
            .collect();
        Self {
            head,
            rows: Vec::new(),
        }
    }

    /// Adds a row; it has one cell per column.
    pub fn row(&mut self, cells: Vec<String>) {
        assert_eq!(cells.len(), self.head.len(), "a row of {cells:?}");
        self.rows.push(cells);
    }

    /// The table as Markdown, a line per row.
    pub fn markdown(&self) -> String {
        let line = |cells: &mut dyn Iterator<Item = &str>| {
            let mut l = String::from("|");
            for c in cells {
                l += " ";
                l += c;
                l += " |";
            }
            l + "\n"
        };
        let mut t = line(&mut self.head.iter().map(|(n, _)| n.as_str()));
        t += "|";
        for (_, right) in &self.head {
            t += if *right { "---:|" } else { "---|" };
        }
        t += "\n";
        for r in &self.rows {
            t += &line(&mut r.iter().map(String::as_str));
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_markdown_with_alignment() {
        let mut t = Table::new(&[Col::L("mesh"), Col::R("seeds")]);
        t.row(vec!["spot".into(), "4096".into()]);
        assert_eq!(
            t.markdown(),
            "| mesh | seeds |\n|---|---:|\n| spot | 4096 |\n"
        );
    }

    #[test]
    #[should_panic(expected = "a row of")]
    fn refuses_a_short_row() {
        Table::new(&[Col::L("a"), Col::L("b")]).row(vec!["x".into()]);
    }
}

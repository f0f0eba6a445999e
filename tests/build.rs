//! Collects every ```rust block of the README and of `docs/*.md` into one Markdown file that
//! `src/lib.rs` includes as documentation, so that `cargo test` compiles and runs each block as
//! a doctest. A block may need values it does not show (a problem, a plan, a time): they come
//! from `snippets/<document>-<k>.rs` (k counts the document's rust blocks from 0), placed
//! before the block inside the doctest's hidden `main`.

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut documents = vec![root.join("README.md")];
    let mut docs: Vec<_> = fs::read_dir(root.join("docs"))
        .expect("docs/ exists")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    documents.extend(docs);
    println!("cargo:rerun-if-changed=snippets");
    let mut out = String::from("Every rust block of the README and `docs/`, compiled and run.\n\n");
    for doc in &documents {
        println!("cargo:rerun-if-changed={}", doc.display());
        let name = doc.file_stem().unwrap().to_string_lossy().to_lowercase();
        let text = fs::read_to_string(doc).expect("document readable");
        for (k, block) in rust_blocks(&text).iter().enumerate() {
            let prelude_path = root.join("tests/snippets").join(format!("{name}-{k}.rs"));
            println!("cargo:rerun-if-changed={}", prelude_path.display());
            let prelude = fs::read_to_string(&prelude_path).unwrap_or_default();
            writeln!(out, "{name}.md, rust block {k}:\n\n```rust").unwrap();
            out.push_str("# fn main() -> Result<(), Box<dyn std::error::Error>> {\n");
            for line in prelude.lines() {
                writeln!(out, "# {line}").unwrap();
            }
            for line in block {
                writeln!(out, "{line}").unwrap();
            }
            out.push_str("# Ok(())\n# }\n```\n\n");
        }
    }
    let dest = Path::new(&std::env::var("OUT_DIR").unwrap()).join("snippets.md");
    fs::write(dest, out).expect("OUT_DIR writable");
}

/// The lines of each ```rust block, with the fence's indentation removed.
fn rust_blocks(text: &str) -> Vec<Vec<String>> {
    let mut blocks = Vec::new();
    let mut current: Option<(usize, Vec<String>)> = None;
    for line in text.lines() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        match &mut current {
            None if trimmed.starts_with("```rust") => current = Some((indent, Vec::new())),
            None => {}
            Some(_) if trimmed.starts_with("```") => blocks.push(current.take().unwrap().1),
            Some((fence, lines)) => {
                let cut = line.len() - line.trim_start().len();
                lines.push(line[cut.min(*fence)..].to_string());
            }
        }
    }
    blocks
}

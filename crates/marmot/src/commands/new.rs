//! `marmot new KIND`: a commented template of a scenario kind.

use anyhow::Context;

use crate::cli::NewArgs;
use crate::report::print_stdout;
use crate::scenario::TEMPLATES;

/// Prints the template of `args.kind`, or writes it to `--output`.
pub fn run(args: &NewArgs) -> anyhow::Result<()> {
    let Some((_, text)) = TEMPLATES.iter().find(|(kind, _)| *kind == args.kind) else {
        anyhow::bail!("no template for kind `{}`", args.kind);
    };
    let Some(path) = &args.output else {
        print_stdout(text)?;
        return Ok(());
    };
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(path)
        .with_context(|| {
            format!(
                "--output {}: cannot create (an existing file is never overwritten)",
                path.display()
            )
        })?;
    std::io::Write::write_all(&mut file, text.as_bytes())
        .with_context(|| format!("cannot write {}", path.display()))
}

//! A run folder that holds what its scene needs: the scene's copy (`scene.toml`) names its
//! fits files and mesh relative to itself, and those files are copied beside it (`fits/`,
//! `mesh/`), so the folder resumes, and reruns, on any machine and from any working folder.
//!
//! The files a scene names are `liquid.cross_model`, `liquid.same_model` and each
//! `liquid.wall_model` that ends in `.toml` (a fits file, with the solver table of a
//! `[form.table]` file beside it), and `impeller.stl`. Built-in model names are kept as
//! they are. The copy keeps the scene's text, comments included (toml_edit), and changes
//! those values only.

use crate::error::{Error, Result};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use toml_edit::{DocumentMut, Item, Value};

/// The scene's values that name input files: (table, key), each a string or (for
/// `wall_model`) an array of strings. Only values ending in `.toml` are files under
/// `liquid`.
const FILE_KEYS: [(&str, &str); 4] = [
    ("liquid", "cross_model"),
    ("liquid", "same_model"),
    ("liquid", "wall_model"),
    ("impeller", "stl"),
];

/// Whether the value of `key` names a file (a fits file for the models, any path for a mesh).
fn names_file(key: &str, value: &str) -> bool {
    key == "stl" || value.ends_with(".toml")
}

fn invalid(path: &Path, what: impl std::fmt::Display) -> Error {
    Error::Invalid(format!("{}: {what}", path.display()))
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.into(),
        source,
    }
}

/// The scene text `text` (read from `path`) with every value that names an input file
/// replaced by `f(key, value)`, formatting and comments kept.
///
/// # Errors
/// Malformed TOML (naming `path`), or the first error of `f`.
pub fn map_inputs(
    text: &str,
    path: &Path,
    mut f: impl FnMut(&str, &str) -> Result<String>,
) -> Result<String> {
    let mut doc: DocumentMut = text.parse().map_err(|e| invalid(path, e))?;
    for (table, key) in FILE_KEYS {
        let Some(item) = doc
            .get_mut(table)
            .and_then(Item::as_table_like_mut)
            .and_then(|t| t.get_mut(key))
        else {
            continue;
        };
        let mut edit = |v: &mut Value| -> Result<()> {
            if let Some(s) = v.as_str().filter(|s| names_file(key, s)) {
                let decor = v.decor().clone();
                *v = Value::from(f(key, s)?);
                *v.decor_mut() = decor;
            }
            Ok(())
        };
        match item.as_value_mut() {
            Some(Value::Array(a)) => a.iter_mut().try_for_each(&mut edit)?,
            Some(v) => edit(v)?,
            None => {}
        }
    }
    Ok(doc.to_string())
}

/// Copies the inputs of the scene `text`, read from `scene`, into the run folder `out` and
/// writes the scene's copy there as `name`, its file values relative to `out`
/// (`fits/NAME.toml`, `mesh/NAME.stl`); its first line says where it was copied from. The
/// text is the one the run loaded (not read again: the file may have changed since).
///
/// # Errors
/// A file that cannot be read or written, or malformed TOML, naming the file.
pub fn keep_scene(text: &str, scene: &Path, out: &Path, name: &str) -> Result<()> {
    let dir = scene.parent().unwrap_or(Path::new(""));
    let mut kept = Kept::default();
    let copy = map_inputs(text, scene, |key, value| {
        let src = dir.join(value);
        if key == "stl" {
            kept.copy(&src, out, "mesh")
        } else {
            kept.copy_fits(&src, out)
        }
    })?;
    let origin = std::fs::canonicalize(scene).unwrap_or_else(|_| scene.into());
    let path = out.join(name);
    std::fs::write(&path, format!("{COPIED_FROM}{}\n{copy}", origin.display())).map_err(io(&path))
}

/// The first line of a run's copy of its scene (its paths are relative to the run folder).
pub const COPIED_FROM: &str = "# meniscus run scene, its input files copied beside it; from ";

/// The files copied so far: source (canonical) → its name in the run folder, so that a file
/// named twice is copied once and two files of one name get two names.
#[derive(Default)]
struct Kept {
    names: BTreeMap<PathBuf, String>,
}

impl Kept {
    /// Copies `src` into `out/folder/` under a name not yet taken by another file; returns
    /// that path relative to `out`.
    fn copy(&mut self, src: &Path, out: &Path, folder: &str) -> Result<String> {
        let key = std::fs::canonicalize(src).map_err(io(src))?;
        if let Some(n) = self.names.get(&key) {
            return Ok(n.clone());
        }
        let stem = src.file_stem().and_then(|s| s.to_str()).unwrap_or("input");
        let ext = src.extension().and_then(|s| s.to_str()).unwrap_or("");
        let name = (1..)
            .map(|k| match k {
                1 => format!("{folder}/{stem}.{ext}"),
                _ => format!("{folder}/{stem}-{k}.{ext}"),
            })
            .find(|n| !self.names.values().any(|v| v == n))
            .expect("an unused name");
        let dst = out.join(&name);
        std::fs::create_dir_all(out.join(folder)).map_err(io(&dst))?;
        std::fs::copy(src, &dst).map_err(io(&dst))?;
        self.names.insert(key, name.clone());
        Ok(name)
    }

    /// Copies the fits file `src` into `out/fits/`, with the solver table a `[form.table]`
    /// file reads (its `file` renamed in the copy where the table's name was taken).
    fn copy_fits(&mut self, src: &Path, out: &Path) -> Result<String> {
        let name = self.copy(src, out, "fits")?;
        let dst = out.join(&name);
        let text = std::fs::read_to_string(&dst).map_err(io(&dst))?;
        let mut doc: DocumentMut = text.parse().map_err(|e| invalid(src, e))?;
        let table = doc
            .get_mut("form")
            .and_then(Item::as_table_like_mut)
            .and_then(|f| f.get_mut("table"))
            .and_then(Item::as_table_like_mut)
            .and_then(|t| t.get_mut("file"));
        if let Some(file) = table {
            let Some(rel) = file.as_str() else {
                return Err(invalid(src, "form.table.file is not a string"));
            };
            let from = src.parent().unwrap_or(Path::new("")).join(rel);
            let copied = self.copy(&from, out, "fits")?;
            let beside = copied.trim_start_matches("fits/").to_string();
            if beside != rel {
                *file = toml_edit::value(beside);
                std::fs::write(&dst, doc.to_string()).map_err(io(&dst))?;
            }
        }
        Ok(name)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_values_are_mapped_and_the_rest_kept() {
        let text = "# a comment\n[impeller]\nstl = \"../m/blade.stl\" # the mesh\n\n\
                    [liquid]\ncross_model = \"../../fits/a.toml\"\nsame_model = \"mikami\"\n\
                    wall_model = [\"x.toml\", \"soulie+lian\"]\n";
        let mut seen = Vec::new();
        let out = map_inputs(text, Path::new("s.toml"), |k, v| {
            seen.push(format!("{k}={v}"));
            Ok(format!("new/{v}"))
        })
        .unwrap();
        assert_eq!(
            seen,
            [
                "cross_model=../../fits/a.toml",
                "wall_model=x.toml",
                "stl=../m/blade.stl"
            ]
        );
        assert!(out.contains("# a comment"), "{out}");
        assert!(
            out.contains("stl = \"new/../m/blade.stl\" # the mesh"),
            "{out}"
        );
        assert!(out.contains("same_model = \"mikami\""), "{out}");
        assert!(
            out.contains("wall_model = [\"new/x.toml\", \"soulie+lian\"]"),
            "{out}"
        );
    }
}

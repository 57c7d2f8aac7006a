//! Models read from a coefficient file in `fits/` (TOML): the functional form, its
//! coefficients, the domain of validity, error figures and provenance.
//!
//! ```toml
//! name = "paper-published"
//!
//! [reference]              # where the form and coefficients come from
//! authors = "…"
//! journal = "…"
//! equations = "Eqs. 15–17 as printed"
//!
//! [provenance]             # how the file was made (free-form strings)
//! source = "transcribed from the paper"
//!
//! [domain]                 # validity: lengths by r_ij, angles in degrees
//! size_ratio = [2.0, 2.0]  # max(r_i, r_j)/min(r_i, r_j)
//! theta_i_deg = [0.0, 0.0]
//! theta_j_deg = [0.0, 60.0]
//! volume = [1e-4, 0.1]     # V = v/r_ij³
//! wall = false             # a sphere–wall fit (then it covers no sphere pair)
//!
//! [errors]                 # optional figures against the Young–Laplace solver
//! force_max_rel = 0.05
//!
//! [form.paper]             # the paper's Eqs. 15–17 (see `paper::PaperForm`)
//! a = [-0.2, -0.09, 1.68]
//! …
//! ```
//!
//! Unknown keys are refused; every error names the file, and the line and key where TOML
//! gives them.

use crate::contact::Contact;
use crate::model::{BridgeModel, Reference, Validity, VolumeScale};
use crate::paper::{Inputs, PaperForm, Regression};
use crate::poly::{Link, PolyForm};
use crate::table::TableModel;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// A coefficient file that could not be used.
#[derive(Debug, Error)]
pub enum FitsError {
    /// The file could not be read.
    #[error("{path}: cannot read the fits file: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The TOML is malformed or does not match the format.
    #[error("{path}: {message}")]
    Format {
        /// The file.
        path: PathBuf,
        /// TOML's message (line, column and key).
        message: String,
    },
    /// A value is outside its valid range.
    #[error("{path}: {field} = {value} is invalid: {why}")]
    Value {
        /// The file.
        path: PathBuf,
        /// The key, dotted.
        field: &'static str,
        /// The value.
        value: String,
        /// Why.
        why: &'static str,
    },
}

/// The functional forms a fits file can hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum Form {
    /// The paper's Eqs. 15–17.
    Paper(PaperForm),
    /// Link-polynomials (`[form.poly.force]`, `[form.poly.rupture]`, `[form.poly.transfer]`;
    /// see [`crate::poly`]).
    Poly(PolyForms),
    /// The tabulated Young–Laplace model (`[form.table] file = "NAME.table.csv"`, the path
    /// relative to the fits file; see [`crate::table`]).
    Table(TableSpec),
}

/// The `[form.table]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TableSpec {
    /// The solver table (CSV), relative to the fits file's folder.
    pub file: String,
}

/// The three link-polynomials of a `[form.poly]` fits file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PolyForms {
    /// F*(θ_j, V, S), log link, with σ = S/V^⅓.
    pub force: PolyForm,
    /// S_B(θ_j, V), log link.
    pub rupture: PolyForm,
    /// TF_i(θ_j, V), logit link.
    pub transfer: PolyForm,
}

/// The `[reference]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceEntry {
    /// Authors and year.
    pub authors: String,
    /// Journal.
    pub journal: String,
    /// Equations.
    pub equations: String,
}

/// The `[domain]` table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// max(r_i, r_j)/min(r_i, r_j).
    pub size_ratio: [f64; 2],
    /// θ_i range [deg].
    pub theta_i_deg: [f64; 2],
    /// θ_j range [deg].
    pub theta_j_deg: [f64; 2],
    /// V range (by r_ij³).
    pub volume: [f64; 2],
    /// A sphere–wall fit: it covers sphere–wall contacts only (a sphere–sphere fit none).
    #[serde(default)]
    pub wall: bool,
}

/// A fits file as stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FitsFile {
    /// Name of the model.
    pub name: String,
    /// Where the form comes from.
    pub reference: ReferenceEntry,
    /// How the file was made.
    #[serde(default)]
    pub provenance: BTreeMap<String, String>,
    /// Validity.
    pub domain: Domain,
    /// Error figures (name → value).
    #[serde(default)]
    pub errors: BTreeMap<String, f64>,
    /// The functional form and its coefficients.
    pub form: Form,
}

/// A model from a fits file.
#[derive(Debug, Clone, PartialEq)]
pub struct FittedBridge {
    /// The file's contents.
    pub file: FitsFile,
    validity: Validity,
    /// The loaded table of a `[form.table]` file.
    table: Option<std::sync::Arc<TableModel>>,
}

impl FittedBridge {
    /// Reads and checks a fits file.
    ///
    /// # Errors
    /// [`FitsError`] naming the file, and the line and key of what is wrong.
    pub fn from_path(path: &Path) -> Result<Self, FitsError> {
        let text = std::fs::read_to_string(path).map_err(|source| FitsError::Read {
            path: path.into(),
            source,
        })?;
        Self::from_toml(&text, path)
    }

    /// Parses and checks the text of a fits file (`path` names it in errors).
    ///
    /// # Errors
    /// As [`FittedBridge::from_path`].
    pub fn from_toml(text: &str, path: &Path) -> Result<Self, FitsError> {
        let file: FitsFile = toml::from_str(text).map_err(|e| FitsError::Format {
            path: path.into(),
            message: e.to_string().trim_end().replace('\n', " | "),
        })?;
        let bad = |field, value: [f64; 2], why| FitsError::Value {
            path: path.into(),
            field,
            value: format!("{value:?}"),
            why,
        };
        let d = &file.domain;
        let ordered = |r: [f64; 2]| r.iter().all(|x| x.is_finite()) && r[0] <= r[1];
        if !(ordered(d.volume) && d.volume[0] > 0.0) {
            return Err(bad("domain.volume", d.volume, "needs 0 < min <= max"));
        }
        if !(ordered(d.size_ratio) && d.size_ratio[0] >= 1.0) {
            return Err(bad(
                "domain.size_ratio",
                d.size_ratio,
                "needs 1 <= min <= max",
            ));
        }
        for (field, r) in [
            ("domain.theta_i_deg", d.theta_i_deg),
            ("domain.theta_j_deg", d.theta_j_deg),
        ] {
            if !(ordered(r) && r[0] >= 0.0 && r[1] < 90.0) {
                return Err(bad(field, r, "needs 0 <= min <= max < 90"));
            }
        }
        if let Form::Poly(p) = &file.form {
            let checks = [
                ("form.poly.force", &p.force, Link::Log, true),
                ("form.poly.rupture", &p.rupture, Link::Log, false),
                ("form.poly.transfer", &p.transfer, Link::Logit, false),
            ];
            for (field, f, link, with_s) in checks {
                if !f.is_consistent() || f.link != link || f.sigma.is_some() != with_s {
                    return Err(FitsError::Value {
                        path: path.into(),
                        field,
                        value: format!("link {:?}, {} exponents, {} coefficients", f.link, f.exponents.len(), f.coefficients.len()),
                        why: "needs as many finite coefficients as exponents (each at most 8), the log link for force and rupture (the force with a sigma range), the logit for transfer",
                    });
                }
            }
        }
        let table = match &file.form {
            Form::Table(spec) => {
                let csv = path.parent().unwrap_or(Path::new(".")).join(&spec.file);
                let t = TableModel::from_csv(&csv).map_err(|message| FitsError::Format {
                    path: path.into(),
                    message: format!("form.table.file: {message}"),
                })?;
                Some(std::sync::Arc::new(t))
            }
            _ => None,
        };
        let source = format!("fits file {}", path.display());
        Ok(Self {
            table,
            ..Self::from_file(file, &source)
        })
    }

    /// A model from coefficients held in memory (for the built-in published ones).
    pub fn from_file(file: FitsFile, source: &str) -> Self {
        let d = &file.domain;
        let validity = Validity {
            volume: (d.volume[0], d.volume[1]),
            volume_scale: VolumeScale::Harmonic,
            theta_i_deg: (d.theta_i_deg[0], d.theta_i_deg[1]),
            theta_j_deg: (d.theta_j_deg[0], d.theta_j_deg[1]),
            size_ratio: (d.size_ratio[0], d.size_ratio[1]),
            // a fits file holds one geometry (`meniscus fit` refuses a table of several)
            spheres: !d.wall,
            wall: d.wall,
            equal_angles: false,
            source: source.into(),
        };
        Self {
            file,
            validity,
            table: None,
        }
    }

    /// The paper's Eqs. 15–17 with the printed coefficients (the contents of
    /// `fits/paper-published.toml`).
    pub fn paper_published() -> Self {
        let file = FitsFile {
            name: "paper".into(),
            reference: ReferenceEntry {
                authors: "the paper (DEM simulations: mixing of dry and wet granular material with different contact angles)".into(),
                journal: "see ../shared/paper".into(),
                equations: "Eqs. 15 (F*), 16 (S_B), 17 (TF_i); theta_j in radians".into(),
            },
            provenance: BTreeMap::from([(
                "source".to_string(),
                "coefficients as printed in the paper".to_string(),
            )]),
            domain: Domain {
                size_ratio: [1.99, 2.01],
                theta_i_deg: [0.0, 0.0],
                theta_j_deg: [0.0, 60.0],
                volume: [1e-4, 0.1],
                wall: false,
            },
            errors: BTreeMap::new(),
            form: Form::Paper(PaperForm::PUBLISHED),
        };
        Self::from_file(
            file,
            "the paper's case r_i = 2 r_j (size ratio 2 within 0.5 %), theta_i = 0, theta_j 0-60 deg; the V range is \
             not printed, 1e-4..0.1 is assumed",
        )
    }
}

fn inputs(c: &Contact) -> Inputs {
    Inputs {
        theta_j: c.theta_j,
        v: c.v,
        s: c.s,
    }
}

impl BridgeModel for FittedBridge {
    fn name(&self) -> &str {
        &self.file.name
    }

    fn reference(&self) -> Reference {
        let r = &self.file.reference;
        Reference::new(&r.authors, &r.journal, &r.equations)
    }

    fn validity(&self) -> Validity {
        self.validity.clone()
    }

    fn force(&self, c: &Contact) -> Option<f64> {
        Some(match &self.file.form {
            Form::Paper(p) => p.force(c.theta_j, c.v, c.s),
            Form::Poly(p) => p.force.eval(&inputs(c)),
            Form::Table(_) => self.table.as_ref()?.force(&inputs(c)),
        })
    }

    fn prepare_force(&self, c: &Contact) -> Option<crate::PreparedForce> {
        match &self.file.form {
            Form::Paper(p) => p.force_form().prepare(c.theta_j, c.v),
            Form::Poly(p) => p.force.prepare(c.theta_j, c.v),
            Form::Table(_) => None,
        }
    }

    fn rupture(&self, c: &Contact) -> Option<f64> {
        Some(match &self.file.form {
            Form::Paper(p) => p.rupture(c.theta_j, c.v),
            Form::Poly(p) => p.rupture.eval(&inputs(c)),
            Form::Table(_) => self.table.as_ref()?.rupture(&inputs(c)),
        })
    }

    fn transfer(&self, c: &Contact) -> Option<f64> {
        Some(match &self.file.form {
            Form::Paper(p) => p.transfer(c.theta_j, c.v),
            Form::Poly(p) => p.transfer.eval(&inputs(c)),
            Form::Table(_) => self.table.as_ref()?.transfer(&inputs(c)),
        })
    }
}

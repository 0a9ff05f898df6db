//! The sweep file (TOML): reading, validating every key before any run, and expanding the cases.
//! The format is described in the README ("Sweeps") and in [`super`].

use super::expr::Expr;
use crate::slave::VarType;
use crate::system::{var_type, SystemFile};
use fmi2::description::{Causality, Variability};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A value a case gives a setting.
#[derive(Clone, Debug, PartialEq)]
pub enum SValue {
    Real(f64),
    Int(i64),
    Bool(bool),
    Text(String),
}

impl SValue {
    /// The value as the summary and the hash write it (a Real in its shortest exact form).
    pub fn text(&self) -> String {
        match self {
            SValue::Real(v) => format!("{v:?}"),
            SValue::Int(v) => v.to_string(),
            SValue::Bool(v) => v.to_string(),
            SValue::Text(s) => s.clone(),
        }
    }
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            SValue::Real(v) => Some(*v),
            SValue::Int(v) => Some(*v as f64),
            _ => None,
        }
    }
    pub fn json(&self) -> serde_json::Value {
        match self {
            SValue::Real(v) => serde_json::json!(v),
            SValue::Int(v) => serde_json::json!(v),
            SValue::Bool(v) => serde_json::json!(v),
            SValue::Text(s) => serde_json::json!(s),
        }
    }
}

/// The master settings a sweep may vary (the others are the system file's).
pub const MASTER_SETTINGS: [&str; 5] = ["start", "stop", "step", "scheme", "extrapolation"];

/// What a setting's name refers to.
#[derive(Clone, Debug, PartialEq)]
pub enum Target {
    /// One of [`MASTER_SETTINGS`].
    Master(&'static str),
    /// `instance.variable`, set like `--set`.
    Variable(VarType),
}

/// One setting of a case.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    pub name: String,
    pub target: Target,
    pub value: SValue,
}

/// One case of the matrix.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    /// Zero-padded number in expansion order (`0001`): its folder under `cases/`, and the
    /// order of the summary.
    pub id: String,
    /// Every setting it applies: the fixed ones, the factors, the seed, the derived ones.
    pub settings: Vec<Setting>,
    /// SHA-256 (hex) of the system file, the FMUs, the settings (sorted by name) and the
    /// `cosim` version.
    pub hash: String,
}

impl Case {
    pub fn get(&self, name: &str) -> Option<&SValue> {
        self.settings.iter().find(|s| s.name == name).map(|s| &s.value)
    }
}

/// A criterion the summary reports, with its limit (the system file's unless overridden).
#[derive(Clone, Debug, PartialEq)]
pub struct SelectedCriterion {
    pub name: String,
    /// `Some` when the sweep file overrides the system file's limit.
    pub limit: Option<f64>,
    /// The margin that counts as 100 % in the operability diagram (`criteria.scales`); `None`:
    /// the limit's magnitude (a criterion with limit 0 and no scale counts as pass or fail only).
    pub scale: Option<f64>,
}

/// A validated sweep.
#[derive(Debug)]
pub struct Sweep {
    /// The sweep file.
    pub file: PathBuf,
    /// The base system file.
    pub system: PathBuf,
    /// The summary's setting columns: the factors, the seed variable, the derived settings.
    pub columns: Vec<String>,
    pub cases: Vec<Case>,
    pub criteria: Vec<SelectedCriterion>,
    /// The two settings of the operability table (x, y); `None` for y with one column only.
    pub operability: Option<(String, Option<String>)>,
    /// The setting with one panel of the operability diagram per value (`operability.panel`).
    pub panel: Option<String>,
    /// Names for values in the diagram (`operability.labels`): setting → value text → label.
    pub labels: BTreeMap<String, BTreeMap<String, String>>,
    /// The unit of each column (from the FMUs' model descriptions; `s` for start, stop, step;
    /// empty when it has none).
    pub units: BTreeMap<String, String>,
    /// The FMU archives of the system (in component order) and their SHA-256.
    pub fmus: Vec<(PathBuf, String)>,
    /// SHA-256 of the system file.
    pub system_sha256: String,
    /// Every file a case reads, for a runner that copies the sweep to another machine: the
    /// sweep file, its case table, the system file and the files it references, the FMUs (an
    /// `.ssp` holds its own).
    pub inputs: Vec<PathBuf>,
}

const TOP_KEYS: [&str; 9] = ["system", "combine", "fixed", "factors", "cases", "seeds", "derived", "criteria", "operability"];

/// The largest case matrix a sweep file may expand to.
pub const MAX_CASES: usize = 1_000_000;

fn hex(b: &[u8]) -> String {
    b.iter().map(|x| format!("{x:02x}")).collect()
}

struct Ctx<'a> {
    file: &'a Path,
    text: &'a str,
    sys: &'a SystemFile,
    descriptions: Vec<fmi2::description::ModelDescription>,
}

/// The line (1-based) of the value at `key` in the TOML `text`: `key` as the errors write it,
/// dotted segments, quoted where needed, with `[n]` for an element (`factors."osc1.x0"[1]`);
/// None when it cannot be followed (a key that is not in the file, a description in words).
pub fn line_of(text: &str, key: &str) -> Option<usize> {
    enum Seg {
        Key(String),
        Index(usize),
    }
    let mut segs = Vec::new();
    let mut chars = key.chars().peekable();
    while let Some(&c) = chars.peek() {
        match c {
            '.' => {
                chars.next();
            }
            '"' => {
                chars.next();
                let k: String = chars.by_ref().take_while(|c| *c != '"').collect();
                segs.push(Seg::Key(k));
            }
            '[' => {
                chars.next();
                let n: String = chars.by_ref().take_while(|c| *c != ']').collect();
                segs.push(Seg::Index(n.parse().ok()?));
            }
            c if c.is_alphanumeric() || c == '_' || c == '-' => {
                let mut k = String::new();
                while let Some(&c) = chars.peek() {
                    if c.is_alphanumeric() || c == '_' || c == '-' {
                        k.push(c);
                        chars.next();
                    } else {
                        break;
                    }
                }
                segs.push(Seg::Key(k));
            }
            _ => return None,
        }
    }
    let doc = toml::de::DeTable::parse(text).ok()?;
    let mut span = None;
    let mut table = Some(doc.get_ref());
    let mut array: Option<&toml::de::DeArray> = None;
    for seg in &segs {
        let v = match seg {
            Seg::Key(k) => table?.iter().find(|(name, _)| name.get_ref().as_ref() == k.as_str()).map(|(name, v)| (name.span(), v))?,
            Seg::Index(i) => array?.get(*i).map(|v| (v.span(), v))?,
        };
        span = Some(v.0);
        let (t, a) = match v.1.get_ref() {
            toml::de::DeValue::Table(t) => (Some(t), None),
            toml::de::DeValue::Array(a) => (None, Some(a)),
            _ => (None, None),
        };
        if let Seg::Index(_) = seg {
            span = Some(v.1.span());
        }
        table = t;
        array = a;
    }
    let start = span?.start;
    Some(text[..start.min(text.len())].matches('\n').count() + 1)
}

impl Ctx<'_> {
    fn err(&self, key: &str, msg: impl std::fmt::Display) -> String {
        match line_of(self.text, key) {
            Some(line) => format!("{}:{line}: {key}: {msg}", self.file.display()),
            None => format!("{}: {key}: {msg}", self.file.display()),
        }
    }

    /// What `name` refers to; the error names the key and what would be right.
    fn target(&self, key: &str, name: &str) -> Result<Target, String> {
        if let Some(m) = MASTER_SETTINGS.iter().find(|m| **m == name) {
            return Ok(Target::Master(m));
        }
        let instances: Vec<&str> = self.sys.components.iter().map(|c| c.name.as_str()).collect();
        let Some((inst, var)) = name.split_once('.') else {
            return Err(self.err(
                key,
                format!("'{name}' is neither a master setting ({}) nor instance.variable (instances: {})", MASTER_SETTINGS.join(", "), instances.join(", ")),
            ));
        };
        let Some(i) = instances.iter().position(|n| *n == inst) else {
            return Err(self.err(key, format!("'{name}': the system has no instance '{inst}' (instances: {})", instances.join(", "))));
        };
        let md = &self.descriptions[i];
        let Some(v) = md.variable(var) else {
            let shown = self.sys.components[i].shown.display();
            let near = closest(var, md.model_variables.iter().map(|v| v.name.as_str()));
            return Err(self.err(
                key,
                format!(
                    "'{name}': the FMU of '{inst}' ({shown}) has no variable '{var}'{}; `cosim info {shown}` lists them",
                    near.map(|n| format!(" (did you mean '{inst}.{n}'?)")).unwrap_or_default()
                ),
            ));
        };
        if !matches!(v.causality, Causality::Parameter | Causality::Input) || v.variability == Variability::Constant {
            return Err(self.err(key, format!("'{name}' is {} {}, not a parameter or input a run can set", v.variability, v.causality)));
        }
        Ok(Target::Variable(var_type(v)))
    }

    /// The unit of a column: a master setting's (`s` for the times), a variable's from its
    /// FMU's model description (its own or its declared type's), else empty.
    fn unit_of(&self, name: &str) -> String {
        if matches!(name, "start" | "stop" | "step") {
            return "s".into();
        }
        let Some((inst, var)) = name.split_once('.') else { return String::new() };
        let Some(i) = self.sys.components.iter().position(|c| c.name == inst) else { return String::new() };
        let md = &self.descriptions[i];
        md.variable(var).map(|v| crate::execution::unit_of(md, v)).unwrap_or_default()
    }

    /// A TOML value for a setting of `target`.
    fn value(&self, key: &str, name: &str, target: &Target, v: &toml::Value) -> Result<SValue, String> {
        let bad = |want: &str| self.err(key, format!("{} is not {want} (for {name})", show(v)));
        let finite = |x: f64| if x.is_finite() { Ok(SValue::Real(x)) } else { Err(self.err(key, format!("{x} is not a finite number (for {name})"))) };
        let number = || match v {
            toml::Value::Float(x) => finite(*x),
            toml::Value::Integer(i) => finite(*i as f64),
            _ => Err(bad("a number")),
        };
        match target {
            Target::Master("scheme") => match v.as_str() {
                Some(s @ ("jacobi" | "jacobi-parallel" | "gauss-seidel" | "iterated")) => Ok(SValue::Text(s.to_string())),
                _ => Err(bad("a scheme: \"jacobi\", \"jacobi-parallel\", \"gauss-seidel\" or \"iterated\"")),
            },
            Target::Master("extrapolation") => match v.as_integer() {
                Some(i @ 0..=2) => Ok(SValue::Int(i)),
                _ => Err(bad("an extrapolation order 0, 1 or 2")),
            },
            Target::Master("step") => match number()? {
                SValue::Real(x) if x > 0.0 => Ok(SValue::Real(x)),
                _ => Err(bad("a positive step [s]")),
            },
            Target::Master(_) => number(),
            Target::Variable(VarType::Real) => number(),
            Target::Variable(VarType::Integer) => match v.as_integer() {
                Some(i) if i32::try_from(i).is_ok() => Ok(SValue::Int(i)),
                _ => Err(bad("an integer (the variable is an FMI Integer)")),
            },
            Target::Variable(VarType::Boolean) => v.as_bool().map(SValue::Bool).ok_or_else(|| bad("true or false (the variable is an FMI Boolean)")),
            Target::Variable(VarType::String) => v.as_str().map(|s| SValue::Text(s.into())).ok_or_else(|| bad("a string")),
        }
    }

    /// A cell of the case table.
    fn cell(&self, key: &str, name: &str, target: &Target, s: &str) -> Result<SValue, String> {
        let s = s.trim();
        let v = match target {
            Target::Master("scheme") | Target::Variable(VarType::String) => toml::Value::String(s.into()),
            Target::Variable(VarType::Boolean) => match s {
                "true" | "1" => toml::Value::Boolean(true),
                "false" | "0" => toml::Value::Boolean(false),
                _ => toml::Value::String(s.into()),
            },
            _ => {
                if let Ok(i) = s.parse::<i64>() {
                    toml::Value::Integer(i)
                } else if let Ok(x) = s.parse::<f64>() {
                    toml::Value::Float(x)
                } else {
                    toml::Value::String(s.into())
                }
            }
        };
        self.value(key, name, target, &v)
    }
}

/// The name among `names` nearest to `s` by edit distance, if it is near (at most a third of
/// its length, and 3, apart): the suggestion of an error.
fn closest<'a>(s: &str, names: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, cb) in b.iter().enumerate() {
                let next = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(row[j + 1] + 1);
                prev = row[j + 1];
                row[j + 1] = next;
            }
        }
        row[b.len()]
    }
    let limit = (s.chars().count() / 3).clamp(1, 3);
    names.map(|n| (distance(s, n), n)).filter(|(d, _)| *d <= limit).min_by_key(|(d, _)| *d).map(|(_, n)| n)
}

fn show(v: &toml::Value) -> String {
    match v {
        toml::Value::String(s) => format!("\"{s}\""),
        toml::Value::Integer(i) => i.to_string(),
        toml::Value::Float(x) => format!("{x:?}"),
        toml::Value::Boolean(b) => b.to_string(),
        toml::Value::Datetime(d) => format!("the date {d}"),
        toml::Value::Array(a) => format!("[{}]", a.iter().map(show).collect::<Vec<_>>().join(", ")),
        toml::Value::Table(_) => "a table".to_string(),
    }
}

fn table<'a>(ctx: &Ctx, t: &'a toml::Table, key: &str) -> Result<Option<&'a toml::Table>, String> {
    match t.get(key) {
        None => Ok(None),
        Some(toml::Value::Table(x)) => Ok(Some(x)),
        Some(v) => Err(ctx.err(key, format!("must be a table ([{key}]), not {}", show(v)))),
    }
}

fn check_keys(ctx: &Ctx, t: &toml::Table, section: &str, known: &[&str]) -> Result<(), String> {
    for k in t.keys() {
        if !known.contains(&k.as_str()) {
            let key = if section.is_empty() { k.clone() } else { format!("{section}.{k}") };
            return Err(ctx.err(&key, format!("unknown key; {} takes {}", if section.is_empty() { "a sweep file".to_string() } else { format!("[{section}]") }, known.join(", "))));
        }
    }
    Ok(())
}

impl Sweep {
    /// Reads and validates `path`. Every key is checked, the cases expanded and each case's
    /// run settings resolved as `cosim run` would, before anything runs; the error is one line
    /// naming the file and the key.
    pub fn load(path: &Path) -> Result<Sweep, String> {
        Sweep::load_shard(path, None)
    }

    /// Reads and validates a sweep file as [`Sweep::load`], but checks the run settings only of
    /// the cases in `shard` (K/N: every N-th from the K-th), for a process that runs only those
    /// (one Dask task per case would otherwise check every case once per case).
    pub fn load_shard(path: &Path, shard: Option<(usize, usize)>) -> Result<Sweep, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
        let doc: toml::Table = text.parse().map_err(|e: toml::de::Error| format!("{}: {}", path.display(), e.to_string().trim_end().replace('\n', " ")))?;
        let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        let system_rel = match doc.get("system") {
            Some(toml::Value::String(s)) => s.clone(),
            Some(v) => return Err(format!("{}: system: must be the path of the base system file (a string), not {}", path.display(), show(v))),
            None => return Err(format!("{}: system: missing; name the base system file, e.g. system = \"../waves-2m.ssd\" (relative to the sweep file)", path.display())),
        };
        let system = base.join(&system_rel);
        let sys = SystemFile::load(&system).map_err(|e| format!("{}: system: {e}", path.display()))?;
        let mut descriptions = Vec::new();
        for c in &sys.components {
            descriptions.push(crate::import::read_description(&c.path).map_err(|e| format!("{}: system: {e}", path.display()))?);
        }
        let ctx = Ctx { file: path, text: &text, sys: &sys, descriptions };
        check_keys(&ctx, &doc, "", &TOP_KEYS)?;

        // fixed settings
        let mut fixed: Vec<Setting> = Vec::new();
        if let Some(t) = table(&ctx, &doc, "fixed")? {
            for (name, v) in t {
                let key = format!("fixed.\"{name}\"");
                let target = ctx.target(&key, name)?;
                let value = ctx.value(&key, name, &target, v)?;
                fixed.push(Setting { name: name.clone(), target, value });
            }
        }
        let defined = |name: &str, fixed: &[Setting], cols: &[(String, Target)]| fixed.iter().any(|s| s.name == name) || cols.iter().any(|(n, _)| n == name);

        // factors or the case table
        let mut cols: Vec<(String, Target)> = Vec::new();
        let mut rows: Vec<Vec<SValue>> = Vec::new();
        let combine = match doc.get("combine") {
            None => "factorial",
            Some(toml::Value::String(s)) if s == "factorial" || s == "zip" => s.as_str(),
            Some(v) => return Err(ctx.err("combine", format!("{} is not \"factorial\" or \"zip\"", show(v)))),
        };
        let mut case_table = None;
        match (table(&ctx, &doc, "factors")?, doc.get("cases")) {
            (Some(_), Some(_)) => return Err(ctx.err("cases", "give either [factors] or a case table (cases = \"file.csv\"), not both")),
            (None, None) => {}
            (Some(t), None) => {
                let mut levels: Vec<Vec<SValue>> = Vec::new();
                for (name, v) in t {
                    let key = format!("factors.\"{name}\"");
                    let target = ctx.target(&key, name)?;
                    if defined(name, &fixed, &cols) {
                        return Err(ctx.err(&key, format!("'{name}' is also in [fixed]; set it in one place")));
                    }
                    let list = match v {
                        toml::Value::Array(a) => a,
                        other => return Err(ctx.err(&key, format!("must be a list of values, e.g. [2.0, 3.5], not {}", show(other)))),
                    };
                    if list.is_empty() {
                        return Err(ctx.err(&key, "empty factor: give at least one value"));
                    }
                    let mut vals = Vec::new();
                    for (k, x) in list.iter().enumerate() {
                        let val = ctx.value(&format!("{key}[{k}]"), name, &target, x)?;
                        // (zip may pair a value with several others)
                        if combine == "factorial" && vals.contains(&val) {
                            return Err(ctx.err(&format!("{key}[{k}]"), format!("{} is listed twice", val.text())));
                        }
                        vals.push(val);
                    }
                    levels.push(vals);
                    cols.push((name.clone(), target));
                }
                if combine == "zip" {
                    let n = levels.first().map_or(0, Vec::len);
                    if let Some((k, l)) = levels.iter().enumerate().find(|(_, l)| l.len() != n) {
                        return Err(ctx.err(
                            &format!("factors.\"{}\"", cols[k].0),
                            format!("combine = \"zip\" pairs the factors' values in order, but this factor has {} values and \"{}\" has {n}", l.len(), cols[0].0),
                        ));
                    }
                    rows = (0..n).map(|i| levels.iter().map(|l| l[i].clone()).collect()).collect();
                } else {
                    let total = levels.iter().try_fold(1usize, |acc, l| acc.checked_mul(l.len()).filter(|n| *n <= MAX_CASES));
                    if total.is_none() {
                        return Err(ctx.err("factors", format!("the full factorial has more than {MAX_CASES} cases")));
                    }
                    rows = vec![vec![]];
                    for l in &levels {
                        rows = rows.iter().flat_map(|r| l.iter().map(move |v| r.iter().cloned().chain([v.clone()]).collect::<Vec<_>>())).collect();
                    }
                }
            }
            (None, Some(v)) => {
                if doc.contains_key("combine") {
                    return Err(ctx.err("combine", "combines [factors]; a case table lists its cases itself; drop combine"));
                }
                let rel = v.as_str().ok_or_else(|| ctx.err("cases", format!("must be the path of a CSV file, not {}", show(v))))?;
                let csv_path = base.join(rel);
                case_table = Some(csv_path.clone());
                let mut rd = csv::ReaderBuilder::new()
                    .trim(csv::Trim::All)
                    .from_path(&csv_path)
                    .map_err(|e| ctx.err("cases", format!("cannot read {}: {e}", csv_path.display())))?;
                let headers = rd.headers().map_err(|e| ctx.err("cases", format!("{}: {e}", csv_path.display())))?.clone();
                for h in headers.iter() {
                    let key = format!("cases ({} column \"{h}\")", csv_path.display());
                    if h.is_empty() {
                        return Err(ctx.err(&key, "a column without a name"));
                    }
                    let target = ctx.target(&key, h)?;
                    if defined(h, &fixed, &cols) {
                        return Err(ctx.err(&key, format!("'{h}' is named twice (in [fixed] or in another column)")));
                    }
                    cols.push((h.to_string(), target));
                }
                for (k, rec) in rd.records().enumerate() {
                    let line = k + 2;
                    let rec = rec.map_err(|e| ctx.err("cases", format!("{} line {line}: {e}", csv_path.display())))?;
                    let mut row = Vec::new();
                    for ((name, target), cell) in cols.iter().zip(rec.iter()) {
                        row.push(ctx.cell(&format!("cases ({} line {line}, column \"{name}\")", csv_path.display()), name, target, cell)?);
                    }
                    rows.push(row);
                }
                if rows.is_empty() {
                    return Err(ctx.err("cases", format!("{} has no case (a header row and at least one row of values)", csv_path.display())));
                }
            }
        }
        if rows.is_empty() {
            // neither factors nor a table: one case (with its seeds)
            rows.push(vec![]);
        }

        // seeds
        let mut seeds: Vec<SValue> = Vec::new();
        if let Some(t) = table(&ctx, &doc, "seeds")? {
            check_keys(&ctx, t, "seeds", &["variable", "count", "start", "list"])?;
            let var = match t.get("variable") {
                None => "riser.waves.seed".to_string(),
                Some(toml::Value::String(s)) => s.clone(),
                Some(v) => return Err(ctx.err("seeds.variable", format!("must be an instance.variable name, not {}", show(v)))),
            };
            let target = ctx.target("seeds.variable", &var)?;
            if target != Target::Variable(VarType::Integer) {
                return Err(ctx.err("seeds.variable", format!("'{var}' is not an Integer variable; a seed is an integer")));
            }
            if defined(&var, &fixed, &cols) {
                return Err(ctx.err("seeds.variable", format!("'{var}' is also a factor or fixed; set it in one place")));
            }
            match (t.get("list"), t.get("count")) {
                (Some(_), Some(_)) => return Err(ctx.err("seeds", "give count (with start) or list, not both")),
                (None, None) => return Err(ctx.err("seeds", "give count = N (seeds start, start + 1, …; start = 1 by default) or list = [..]")),
                (Some(l), None) => {
                    if t.contains_key("start") {
                        return Err(ctx.err("seeds.start", "goes with count, not with list"));
                    }
                    let l = l.as_array().ok_or_else(|| ctx.err("seeds.list", "must be a list of integers"))?;
                    if l.is_empty() {
                        return Err(ctx.err("seeds.list", "is empty: give at least one seed"));
                    }
                    for (k, x) in l.iter().enumerate() {
                        let v = ctx.value(&format!("seeds.list[{k}]"), &var, &target, x)?;
                        if seeds.contains(&v) {
                            return Err(ctx.err(&format!("seeds.list[{k}]"), format!("seed {} is listed twice", v.text())));
                        }
                        seeds.push(v);
                    }
                }
                (None, Some(c)) => {
                    let n = c.as_integer().filter(|n| *n >= 1).ok_or_else(|| ctx.err("seeds.count", format!("{} is not a positive integer", show(c))))?;
                    let start = match t.get("start") {
                        None => 1,
                        Some(s) => s.as_integer().ok_or_else(|| ctx.err("seeds.start", format!("{} is not an integer", show(s))))?,
                    };
                    for k in 0..n {
                        let v = start.checked_add(k).filter(|s| i32::try_from(*s).is_ok()).ok_or_else(|| ctx.err("seeds", "the seeds leave the range of an FMI Integer"))?;
                        seeds.push(SValue::Int(v));
                    }
                }
            }
            if rows.len().checked_mul(seeds.len()).map_or(true, |n| n > MAX_CASES) {
                return Err(ctx.err("seeds", format!("the cases times the seeds are more than {MAX_CASES}")));
            }
            cols.push((var, target));
        }

        // derived settings
        let mut derived: Vec<(String, Target, Expr)> = Vec::new();
        if let Some(t) = table(&ctx, &doc, "derived")? {
            for (name, v) in t {
                let key = format!("derived.\"{name}\"");
                let target = ctx.target(&key, name)?;
                if !matches!(target, Target::Variable(VarType::Real | VarType::Integer) | Target::Master("start" | "stop" | "step")) {
                    return Err(ctx.err(&key, format!("'{name}' is not a number; a derived setting is a Real or Integer variable, or start, stop or step")));
                }
                if defined(name, &fixed, &cols) || derived.iter().any(|(n, ..)| n == name) {
                    return Err(ctx.err(&key, format!("'{name}' is also a factor, a seed or fixed; a derived setting is computed, not given")));
                }
                let src = v.as_str().ok_or_else(|| ctx.err(&key, format!("must be an expression in a string, e.g. \"sqrt(2*pi*riser.waves.Hs/(9.81*0.05))\", not {}", show(v))))?;
                let e = Expr::parse(src).map_err(|m| ctx.err(&key, format!("\"{src}\": {m}")))?;
                for n in e.names() {
                    let known = fixed.iter().any(|s| s.name == n) || cols.iter().any(|(c, _)| *c == n) || derived.iter().any(|(d, ..)| *d == n);
                    if !known {
                        return Err(ctx.err(
                            &key,
                            format!("\"{src}\" refers to '{n}', which is not a factor, a seed, a fixed setting or an earlier derived setting (known: {})", {
                                let mut k: Vec<&str> = fixed.iter().map(|s| s.name.as_str()).chain(cols.iter().map(|(c, _)| c.as_str())).chain(derived.iter().map(|(d, ..)| d.as_str())).collect();
                                if k.is_empty() {
                                    k.push("none");
                                }
                                k.join(", ")
                            })
                        ));
                    }
                }
                derived.push((name.clone(), target, e));
            }
        }

        // criteria
        let declared: Vec<&str> = sys.settings.criteria.iter().map(|c| c.name.as_str()).collect();
        let mut criteria: Vec<SelectedCriterion> = declared.iter().map(|n| SelectedCriterion { name: n.to_string(), limit: None, scale: None }).collect();
        if let Some(t) = table(&ctx, &doc, "criteria")? {
            check_keys(&ctx, t, "criteria", &["only", "limits", "scales"])?;
            let known = |key: &str, n: &str| -> Result<(), String> {
                if declared.contains(&n) {
                    Ok(())
                } else {
                    Err(ctx.err(
                        key,
                        format!("'{n}' is not a criterion of {} (its criteria: {})", system.display(), if declared.is_empty() { "none".to_string() } else { declared.iter().map(|d| format!("\"{d}\"")).collect::<Vec<_>>().join(", ") }),
                    ))
                }
            };
            if let Some(v) = t.get("only") {
                let l = v.as_array().ok_or_else(|| ctx.err("criteria.only", "must be a list of criterion names"))?;
                if l.is_empty() {
                    return Err(ctx.err("criteria.only", "is empty; leave it out to evaluate every criterion of the system file"));
                }
                criteria.clear();
                for (k, x) in l.iter().enumerate() {
                    let key = format!("criteria.only[{k}]");
                    let n = x.as_str().ok_or_else(|| ctx.err(&key, format!("{} is not a criterion name (a string)", show(x))))?;
                    known(&key, n)?;
                    if criteria.iter().any(|c| c.name == n) {
                        return Err(ctx.err(&key, format!("'{n}' is listed twice")));
                    }
                    criteria.push(SelectedCriterion { name: n.to_string(), limit: None, scale: None });
                }
            }
            if let Some(v) = t.get("limits") {
                let l = v.as_table().ok_or_else(|| ctx.err("criteria.limits", "must be a table of criterion name = limit"))?;
                for (n, x) in l {
                    let key = format!("criteria.limits.\"{n}\"");
                    known(&key, n)?;
                    let lim = x.as_float().or_else(|| x.as_integer().map(|i| i as f64)).filter(|f| f.is_finite()).ok_or_else(|| ctx.err(&key, format!("{} is not a finite number", show(x))))?;
                    let c = criteria.iter_mut().find(|c| c.name == *n).ok_or_else(|| ctx.err(&key, format!("'{n}' is not among criteria.only")))?;
                    c.limit = Some(lim);
                }
            }
            if let Some(v) = t.get("scales") {
                let l = v.as_table().ok_or_else(|| ctx.err("criteria.scales", "must be a table of criterion name = the margin that counts as 100 % in the operability diagram"))?;
                for (n, x) in l {
                    let key = format!("criteria.scales.\"{n}\"");
                    known(&key, n)?;
                    let sc = x.as_float().or_else(|| x.as_integer().map(|i| i as f64)).filter(|f| f.is_finite() && *f > 0.0).ok_or_else(|| ctx.err(&key, format!("{} is not a positive finite number", show(x))))?;
                    let c = criteria.iter_mut().find(|c| c.name == *n).ok_or_else(|| ctx.err(&key, format!("'{n}' is not among criteria.only")))?;
                    c.scale = Some(sc);
                }
            }
        }

        let columns: Vec<String> = cols.iter().map(|(n, _)| n.clone()).chain(derived.iter().map(|(n, ..)| n.clone())).collect();

        // operability
        let mut panel = None;
        let mut labels: BTreeMap<String, BTreeMap<String, String>> = BTreeMap::new();
        let operability = match table(&ctx, &doc, "operability")? {
            None => match columns.len() {
                0 => None,
                1 => Some((columns[0].clone(), None)),
                _ => Some((columns[0].clone(), Some(columns[1].clone()))),
            },
            Some(t) => {
                check_keys(&ctx, t, "operability", &["x", "y", "panel", "labels"])?;
                let pick = |k: &str| -> Result<Option<String>, String> {
                    match t.get(k) {
                        None => Ok(None),
                        Some(toml::Value::String(s)) if columns.contains(s) => Ok(Some(s.clone())),
                        Some(v) => Err(ctx.err(&format!("operability.{k}"), format!("{} is not a factor, the seed or a derived setting (columns: {})", show(v), columns.join(", ")))),
                    }
                };
                let x = pick("x")?.ok_or_else(|| ctx.err("operability.x", "missing: name the factor along the table's columns"))?;
                let y = pick("y")?;
                if y.as_ref() == Some(&x) {
                    return Err(ctx.err("operability.y", "is the same as x"));
                }
                panel = pick("panel")?;
                if panel.as_ref().is_some_and(|p| *p == x || Some(p) == y.as_ref()) {
                    return Err(ctx.err("operability.panel", "is the same as x or y"));
                }
                if panel.is_some() && y.is_none() {
                    return Err(ctx.err("operability.panel", "needs operability.y too"));
                }
                if let Some(v) = t.get("labels") {
                    let lt = v.as_table().ok_or_else(|| ctx.err("operability.labels", "must be a table: setting = { value = \"label\", ... }"))?;
                    for (name, m) in lt {
                        let key = format!("operability.labels.\"{name}\"");
                        if !columns.contains(name) {
                            return Err(ctx.err(&key, format!("'{name}' is not a factor, the seed or a derived setting (columns: {})", columns.join(", "))));
                        }
                        let m = m.as_table().ok_or_else(|| ctx.err(&key, "must be a table of value = \"label\", e.g. { 1 = \"crest\" }"))?;
                        let mut out = BTreeMap::new();
                        for (val, label) in m {
                            let label = label.as_str().ok_or_else(|| ctx.err(&format!("{key}.\"{val}\""), format!("{} is not a label (a string)", show(label))))?;
                            out.insert(val.clone(), label.to_string());
                        }
                        labels.insert(name.clone(), out);
                    }
                }
                Some((x, y))
            }
        };
        let units: BTreeMap<String, String> = columns.iter().map(|c| (c.clone(), ctx.unit_of(c))).collect();

        // hashes of what a case's result depends on
        let sys_bytes = std::fs::read(&system).map_err(|e| format!("{}: system: cannot read {}: {e}", path.display(), system.display()))?;
        let system_sha256 = hex(&Sha256::digest(&sys_bytes));
        let mut fmus = Vec::new();
        for c in &sys.components {
            let b = std::fs::read(&c.path).map_err(|e| format!("{}: system: cannot read {}: {e}", path.display(), c.shown.display()))?;
            fmus.push((c.shown.clone(), hex(&Sha256::digest(&b))));
        }
        // the parameter sets and plot descriptions the system file reads change a case too
        let mut referenced = Vec::new();
        for p in &sys.referenced {
            let b = std::fs::read(p).map_err(|e| format!("{}: system: cannot read {}: {e}", path.display(), p.display()))?;
            referenced.push(hex(&Sha256::digest(&b)));
        }
        let is_ssp = sys._unpacked.is_some();
        let mut inputs: Vec<PathBuf> = vec![path.to_path_buf()];
        inputs.extend(case_table.clone());
        inputs.push(system.clone());
        if !is_ssp {
            inputs.extend(sys.referenced.iter().cloned());
            inputs.extend(sys.components.iter().map(|c| c.path.clone()));
        }
        inputs.dedup();

        // what every case's hash starts from, digested once
        let base_digest = base_hash(&sys_bytes, &fmus, &referenced);

        // expand
        let n_cases = rows.len() * seeds.len().max(1);
        let width = n_cases.to_string().len().max(4);
        let mut cases = Vec::with_capacity(n_cases);
        for row in &rows {
            let seed_iter: Vec<Option<&SValue>> = if seeds.is_empty() { vec![None] } else { seeds.iter().map(Some).collect() };
            for seed in seed_iter {
                let mut settings = fixed.clone();
                for ((name, target), v) in cols.iter().zip(row.iter().chain(seed)) {
                    settings.push(Setting { name: name.clone(), target: target.clone(), value: v.clone() });
                }
                let id = format!("{:0width$}", cases.len() + 1);
                for (name, target, e) in &derived {
                    let key = format!("derived.\"{name}\"");
                    let x = e
                        .eval(&|n| settings.iter().find(|s| s.name == n).and_then(|s| s.value.as_f64()))
                        .map_err(|m| ctx.err(&key, format!("case {id}: {m} (not a number)")))?;
                    let given = settings.iter().filter(|s| s.name != *name).map(|s| format!("{} = {}", s.name, s.value.text())).collect::<Vec<_>>().join(", ");
                    if !x.is_finite() {
                        return Err(ctx.err(&key, format!("case {id} ({given}): the expression gives {x}")));
                    }
                    let value = if *target == Target::Variable(VarType::Integer) {
                        let r = x.round();
                        if (x - r).abs() > 1e-9 * r.abs().max(1.0) || i32::try_from(r as i64).is_err() {
                            return Err(ctx.err(&key, format!("case {id} ({given}): the expression gives {x}, but '{name}' is an FMI Integer")));
                        }
                        SValue::Int(r as i64)
                    } else {
                        SValue::Real(x)
                    };
                    settings.push(Setting { name: name.clone(), target: target.clone(), value });
                }
                // the run settings of the case, resolved as `cosim run` resolves them
                if shard.map_or(true, |(k, n)| cases.len() % n == k) {
                    crate::execution::resolve(&sys, &super::run_options(&settings)).map_err(|e| format!("{}: case {id} ({}): {e}", path.display(), describe(&settings)))?;
                }
                let hash = case_hash(&base_digest, &settings);
                cases.push(Case { id, settings, hash });
            }
        }
        for (name, m) in &labels {
            let mut taken: Vec<String> = Vec::new();
            for c in &cases {
                if let Some(v) = c.get(name).map(|v| v.text()) {
                    if !taken.contains(&v) {
                        taken.push(v);
                    }
                }
            }
            if let Some(k) = m.keys().find(|k| !taken.contains(k)) {
                return Err(ctx.err(&format!("operability.labels.\"{name}\""), format!("'{k}' is not a value '{name}' takes (its values: {})", taken.join(", "))));
            }
        }
        Ok(Sweep { file: path.to_path_buf(), system, columns, cases, criteria, operability, panel, labels, units, fmus, system_sha256, inputs })
    }
}

/// `name = value, …` of the settings.
pub fn describe(settings: &[Setting]) -> String {
    settings.iter().map(|s| format!("{} = {}", s.name, s.value.text())).collect::<Vec<_>>().join(", ")
}

/// The content hash of a case: SHA-256 over a format tag, the `cosim` version, the system
/// file's bytes, each FMU's SHA-256 (component order) and the settings sorted by name, each
/// `name=value` with the value's type.
/// The SHA-256 of what every case of a sweep shares: the `cosim` version, the system file's
/// bytes, each FMU's and each referenced file's SHA-256.
fn base_hash(system: &[u8], fmus: &[(PathBuf, String)], referenced: &[String]) -> [u8; 32] {
    let mut h = Sha256::new();
    h.update(b"riser-cosim sweep base 1\n");
    h.update(format!("cosim {}\n", env!("CARGO_PKG_VERSION")).as_bytes());
    h.update((system.len() as u64).to_le_bytes());
    h.update(system);
    for (_, f) in fmus {
        h.update(f.as_bytes());
        h.update(b"\n");
    }
    for f in referenced {
        h.update(b"referenced ");
        h.update(f.as_bytes());
        h.update(b"\n");
    }
    h.finalize().into()
}

/// A case's content hash: the sweep's base hash and the case's settings (sorted by name, with
/// their types).
fn case_hash(base: &[u8; 32], settings: &[Setting]) -> String {
    let mut h = Sha256::new();
    h.update(b"riser-cosim sweep case 2\n");
    h.update(base);
    let mut s: Vec<&Setting> = settings.iter().collect();
    s.sort_by(|a, b| a.name.cmp(&b.name));
    for x in s {
        let ty = match x.value {
            SValue::Real(_) => "r",
            SValue::Int(_) => "i",
            SValue::Bool(_) => "b",
            SValue::Text(_) => "s",
        };
        h.update(format!("{}={ty}:{}\n", x.name, x.value.text()).as_bytes());
    }
    hex(&h.finalize())
}

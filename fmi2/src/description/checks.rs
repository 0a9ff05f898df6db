//! The semantic checks of FMI 2.0 chapter 2.2 that a master relies on, FMPy's rules, and the
//! structured naming convention.

use super::*;

impl ModelDescription {
    /// Semantic checks of FMI 2.0 chapter 2.2 that a master relies on. Returns one sentence per problem.
    pub fn check(&self) -> Vec<String> {
        use std::collections::{HashMap, HashSet};
        let mut p = Vec::new();
        if self.fmi_version != "2.0" {
            p.push(format!("fmiVersion is '{}', expected '2.0'", self.fmi_version));
        }
        if self.co_simulation.is_none() && self.model_exchange.is_none() {
            p.push("neither <CoSimulation> nor <ModelExchange> is present".into());
        }
        if let Some(cs) = &self.co_simulation {
            if !is_c_identifier(&cs.model_identifier) {
                p.push(format!("CoSimulation modelIdentifier '{}' is not a valid C identifier", cs.model_identifier));
            }
        }
        let units: HashSet<&str> = self.unit_definitions.iter().map(|u| u.name.as_str()).collect();
        let types: HashMap<&str, &SimpleType> = self.type_definitions.iter().map(|t| (t.name.as_str(), t)).collect();
        let mut names = HashSet::new();
        let mut vrs: HashMap<(BaseType, u32), &str> = HashMap::new();
        for v in &self.model_variables {
            if !names.insert(v.name.as_str()) {
                p.push(format!("variable name '{}' is used twice", v.name));
            }
            let bt = v.kind.base_type();
            if let Some(other) = vrs.insert((bt, v.value_reference), &v.name) {
                // Aliases are legal in FMI 2.0 but our checks flag them when the causalities conflict.
                if v.causality != Causality::Local {
                    p.push(format!("variables '{}' and '{}' share the {} value reference {}", other, v.name, bt, v.value_reference));
                }
            }
            if let VarKind::Real(a) = &v.kind {
                // the unit of the variable, or else of its declared type (FMI 2.0 section 2.2.3)
                let declared_unit = a.declared_type.as_deref().and_then(|t| types.get(t)).and_then(|t| match &t.kind {
                    VarKind::Real(r) => r.unit.as_deref(),
                    _ => None,
                });
                let unit = a.unit.as_deref().or(declared_unit);
                if let Some(u) = unit {
                    if !units.contains(u) {
                        p.push(format!("variable '{}' uses unit '{}' which is not in <UnitDefinitions>", v.name, u));
                    }
                }
                if let Some(d) = &a.display_unit {
                    let offered = unit.and_then(|u| self.unit_definitions.iter().find(|x| x.name == u)).is_some_and(|u| u.display_units.iter().any(|x| &x.name == d));
                    if !offered {
                        p.push(match unit {
                            Some(u) => format!("variable '{}' has displayUnit '{d}', which <UnitDefinitions> does not define for its unit '{u}'", v.name),
                            None => format!("variable '{}' has displayUnit '{d}' but no unit", v.name),
                        });
                    }
                }
                if let (Some(lo), Some(hi)) = (a.min, a.max) {
                    if lo > hi {
                        p.push(format!("variable '{}' has min {} > max {}", v.name, lo, hi));
                    }
                }
                if let (Some(s), Some(lo)) = (a.start, a.min) {
                    if s < lo {
                        p.push(format!("variable '{}' has start {} below min {}", v.name, s, lo));
                    }
                }
                if let (Some(s), Some(hi)) = (a.start, a.max) {
                    if s > hi {
                        p.push(format!("variable '{}' has start {} above max {}", v.name, s, hi));
                    }
                }
            }
            if let VarKind::Enumeration(a) = &v.kind {
                if !types.contains_key(a.declared_type.as_str()) {
                    p.push(format!("variable '{}' declares type '{}' which is not in <TypeDefinitions>", v.name, a.declared_type));
                }
            }
            let init = v.effective_initial();
            let needs_start = matches!(v.causality, Causality::Parameter | Causality::Input) || matches!(init, Some(Initial::Exact) | Some(Initial::Approx));
            if needs_start && !v.kind.has_start() {
                p.push(format!("variable '{}' ({}) needs a start value", v.name, v.causality));
            }
            if init == Some(Initial::Calculated) && v.kind.has_start() {
                p.push(format!("variable '{}' has initial=\"calculated\" and must not have a start value", v.name));
            }
            if v.causality == Causality::Parameter && !matches!(v.variability, Variability::Fixed | Variability::Tunable) {
                p.push(format!("parameter '{}' must be fixed or tunable, not {}", v.name, v.variability));
            }
            if v.causality == Causality::Input && v.initial.is_some() {
                p.push(format!("input '{}' must not define 'initial'", v.name));
            }
        }
        self.check_like_fmpy(&mut p);
        let n = self.model_variables.len() as u32;
        let outputs: Vec<u32> = (1..=n).filter(|&i| self.model_variables[(i - 1) as usize].causality == Causality::Output).collect();
        let listed: Vec<u32> = self.model_structure.outputs.iter().map(|u| u.index).collect();
        if outputs != listed {
            p.push(format!("ModelStructure/Outputs lists indices {:?} but the outputs are at {:?}", listed, outputs));
        }
        for u in self.model_structure.outputs.iter().chain(&self.model_structure.initial_unknowns).chain(&self.model_structure.derivatives) {
            if u.index == 0 || u.index > n {
                p.push(format!("ModelStructure refers to variable index {} but there are {} variables", u.index, n));
            }
            for d in u.dependencies.iter().flatten() {
                if *d == 0 || *d > n {
                    p.push(format!("ModelStructure: dependency index {} of unknown {} is out of range", d, u.index));
                }
            }
        }
        p
    }
}

impl ModelDescription {
    /// The rules of FMPy's `validate_fmu` (fmpy/validation.py, FMPy 0.3) that [`check`](Self::check)
    /// had not covered, so that `cosim check` refuses what it refuses: only Real variables are
    /// continuous; the legal combinations of causality, variability and initial (FMI 2.0 section
    /// 2.2.7); no start value on the independent variable; variable names of the declared naming
    /// convention (section 2.2.9); dependencies and dependenciesKind of equal length and known
    /// kinds; derivatives that refer to variables with a `derivative` attribute; and InitialUnknowns
    /// that list exactly the outputs with initial approx or calculated, the calculated parameters
    /// and the states and derivatives with initial approx or calculated (section 2.2.8).
    fn check_like_fmpy(&self, p: &mut Vec<String>) {
        use Causality as C;
        use Variability as V;
        for v in &self.model_variables {
            if !matches!(v.kind, VarKind::Real(_)) && v.variability == V::Continuous {
                p.push(format!(
                    "variable '{}' is of type {} and declared variability=\"continuous\" (the default when the attribute is absent); only Real variables can be continuous (FMI 2.0 section 2.2.7): declare it discrete",
                    v.name,
                    v.kind.base_type()
                ));
                continue;
            }
            // FMPy's default for an input's initial is exact (FMI 2.0 Table 2.2.7 leaves it open)
            let init = v.effective_initial().or((v.causality == C::Input).then_some(Initial::Exact));
            // the table of FMI 2.0 section 2.2.7, one legal combination per line
            #[allow(clippy::match_like_matches_macro)]
            let legal = match (v.causality, v.variability, init) {
                (C::Parameter, V::Fixed | V::Tunable, Some(Initial::Exact)) => true,
                (C::CalculatedParameter, V::Fixed | V::Tunable, Some(Initial::Calculated | Initial::Approx)) => true,
                (C::Input, V::Discrete | V::Continuous, Some(Initial::Exact)) => true,
                (C::Output, V::Constant, Some(Initial::Exact)) => true,
                (C::Output, V::Discrete | V::Continuous, Some(_)) => true,
                (C::Local, V::Constant, Some(Initial::Exact)) => true,
                (C::Local, V::Fixed | V::Tunable, Some(Initial::Calculated | Initial::Approx)) => true,
                (C::Local, V::Discrete | V::Continuous, Some(_)) => true,
                (C::Independent, V::Continuous, None) => true,
                _ => false,
            };
            // parameters of another variability and inputs with initial are reported above
            let reported = (v.causality == C::Parameter && !matches!(v.variability, V::Fixed | V::Tunable)) || (v.causality == C::Input && v.initial.is_some());
            if !legal && !reported {
                let init = v.initial.map(|i| format!(" and initial=\"{i}\"")).unwrap_or_default();
                p.push(format!(
                    "variable '{}': the combination causality=\"{}\" and variability=\"{}\"{init} is not allowed (FMI 2.0 section 2.2.7)",
                    v.name, v.causality, v.variability
                ));
            }
            if v.causality == C::Independent && v.kind.has_start() {
                p.push(format!("variable '{}' has causality=\"independent\" and must not have a start value", v.name));
            }
        }
        match self.variable_naming_convention.as_deref() {
            Some("structured") => {
                for v in &self.model_variables {
                    if let Err(at) = structured_name(&v.name) {
                        p.push(format!(
                            "variable name '{}' is not a legal name for variableNamingConvention=\"structured\" (FMI 2.0 section 2.2.9; the first bad character is at position {at})",
                            v.name
                        ));
                    }
                }
            }
            _ => {
                for v in &self.model_variables {
                    if v.name.contains(['\r', '\n', '\t']) {
                        p.push(format!("variable name {:?} contains a carriage return, line feed or tab", v.name));
                    }
                }
            }
        }
        let ms = &self.model_structure;
        let n = self.model_variables.len();
        let name = |i: u32| self.model_variables.get(i as usize - 1).map_or("?", |v| v.name.as_str());
        for (list, what) in [(&ms.outputs, "Outputs"), (&ms.derivatives, "Derivatives"), (&ms.initial_unknowns, "InitialUnknowns")] {
            for u in list.iter().filter(|u| u.index >= 1 && u.index as usize <= n) {
                match (&u.dependencies, &u.dependencies_kind) {
                    (None, Some(_)) => p.push(format!("ModelStructure/{what}: the unknown '{}' has dependenciesKind but no dependencies", name(u.index))),
                    (Some(d), Some(k)) if d.len() != k.len() => p.push(format!(
                        "ModelStructure/{what}: the unknown '{}' lists {} dependencies but {} dependenciesKind",
                        name(u.index),
                        d.len(),
                        k.len()
                    )),
                    _ => {}
                }
                for k in u.dependencies_kind.iter().flatten() {
                    if !matches!(k.as_str(), "dependent" | "constant" | "fixed" | "tunable" | "discrete") {
                        p.push(format!("ModelStructure/{what}: the unknown '{}' has dependenciesKind '{k}' (allowed: dependent, constant, fixed, tunable, discrete)", name(u.index)));
                    }
                }
            }
        }
        let var = |i: u32| self.model_variables.get((i as usize).wrapping_sub(1));
        let mut expected: Vec<u32> = Vec::new();
        for (k, v) in self.model_variables.iter().enumerate() {
            let approx_or_calc = matches!(v.effective_initial(), Some(Initial::Approx | Initial::Calculated));
            if (v.causality == C::Output && approx_or_calc) || v.causality == C::CalculatedParameter {
                expected.push(k as u32 + 1);
            }
        }
        for u in &ms.derivatives {
            let Some(d) = var(u.index) else { continue };
            let state = match &d.kind {
                VarKind::Real(a) => a.derivative,
                _ => None,
            };
            let Some(state) = state else {
                p.push(format!("ModelStructure/Derivatives lists '{}', which has no derivative attribute (it must be the derivative of a state)", d.name));
                continue;
            };
            for i in [state, u.index] {
                if var(i).is_some_and(|x| matches!(x.effective_initial(), Some(Initial::Approx | Initial::Calculated))) {
                    expected.push(i);
                }
            }
        }
        expected.sort_unstable();
        expected.dedup();
        let mut listed: Vec<u32> = ms.initial_unknowns.iter().map(|u| u.index).collect();
        listed.sort_unstable();
        listed.dedup();
        if listed != expected {
            let names = |l: &[u32]| l.iter().map(|&i| format!("'{}'", name(i))).collect::<Vec<_>>().join(", ");
            let missing: Vec<u32> = expected.iter().copied().filter(|i| !listed.contains(i)).collect();
            let extra: Vec<u32> = listed.iter().copied().filter(|i| !expected.contains(i) && *i >= 1 && (*i as usize) <= n).collect();
            if listed.is_empty() {
                p.push(format!(
                    "ModelStructure has no <InitialUnknowns>, but FMI 2.0 (section 2.2.8) requires one listing {} (outputs with initial approx or calculated, calculated parameters)",
                    names(&expected)
                ));
            } else {
                if !missing.is_empty() {
                    p.push(format!("ModelStructure/InitialUnknowns does not list {} (FMI 2.0 section 2.2.8)", names(&missing)));
                }
                if !extra.is_empty() {
                    p.push(format!("ModelStructure/InitialUnknowns lists {}, which are not initial unknowns (FMI 2.0 section 2.2.8)", names(&extra)));
                }
            }
        }
    }
}

/// A variable name of the structured naming convention (FMI 2.0 section 2.2.9):
/// `identifier | "der(" identifier ["," unsignedInteger] ")"`, with
/// `identifier = bname [arrayIndices] {"." bname [arrayIndices]}`, `bname = nondigit {nondigit |
/// digit} | qname`, `qname = "'" (qchar | escape) {qchar | escape} "'"`. Err: the byte position of
/// the first character that does not fit.
pub fn structured_name(name: &str) -> Result<(), usize> {
    let b = name.as_bytes();
    let nondigit = |c: u8| c == b'_' || c.is_ascii_alphabetic();
    let digits = |mut i: usize| -> Result<usize, usize> {
        let s = i;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
        if i == s { Err(i) } else { Ok(i) }
    };
    let bname = |mut i: usize| -> Result<usize, usize> {
        match b.get(i) {
            Some(&c) if nondigit(c) => {
                while i < b.len() && (nondigit(b[i]) || b[i].is_ascii_digit()) {
                    i += 1;
                }
                Ok(i)
            }
            Some(b'\'') => {
                i += 1;
                let start = i;
                loop {
                    match b.get(i) {
                        None => return Err(i),
                        Some(b'\'') if i > start => return Ok(i + 1),
                        Some(b'\\') => match b.get(i + 1) {
                            Some(b'\'' | b'"' | b'?' | b'\\' | b'a' | b'b' | b'f' | b'n' | b'r' | b't' | b'v') => i += 2,
                            _ => return Err(i),
                        },
                        Some(&c) if nondigit(c) || c.is_ascii_digit() || b"!#$%&()*+,-./:;<>=?@[]^{}|~ ".contains(&c) => i += 1,
                        Some(_) => return Err(i),
                    }
                }
            }
            _ => Err(i),
        }
    };
    let indices = |mut i: usize| -> Result<usize, usize> {
        if b.get(i) != Some(&b'[') {
            return Ok(i);
        }
        loop {
            i = digits(i + 1)?;
            match b.get(i) {
                Some(b',') => continue,
                Some(b']') => return Ok(i + 1),
                _ => return Err(i),
            }
        }
    };
    let identifier = |mut i: usize| -> Result<usize, usize> {
        i = indices(bname(i)?)?;
        while b.get(i) == Some(&b'.') {
            i = indices(bname(i + 1)?)?;
        }
        Ok(i)
    };
    let end = if let Some(rest) = name.strip_prefix("der(") {
        let _ = rest;
        let mut i = identifier(4)?;
        if b.get(i) == Some(&b',') {
            i = digits(i + 1)?;
        }
        if b.get(i) != Some(&b')') {
            return Err(i);
        }
        i + 1
    } else {
        identifier(0)?
    };
    if end == b.len() { Ok(()) } else { Err(end) }
}

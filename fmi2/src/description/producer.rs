//! Building a description from a producer's variable table: the variable constructors, the
//! Co-Simulation header of this project's FMUs, and `finish`, which adds the unit definitions,
//! the ModelStructure and the GUID (a hash of the rest).

use super::*;

/// A unit table: the SI base-unit exponents of a unit and the display units offered for it
/// (`crate::table::units::known_unit` is the project's).
pub type UnitTable<'a> = &'a dyn Fn(&str) -> Option<(BaseUnit, Vec<DisplayUnit>)>;

/// A variable of a producer's table with the attributes all types share.
fn variable(name: &str, vr: u32, causality: Causality, variability: Variability, description: &str, kind: VarKind) -> ScalarVariable {
    ScalarVariable {
        name: name.into(),
        value_reference: vr,
        description: Some(description.into()),
        causality,
        variability,
        initial: None,
        can_handle_multiple_set_per_time_instant: None,
        kind,
    }
}

/// A Real variable for a producer's variable table.
pub fn real(name: &str, vr: u32, causality: Causality, variability: Variability, unit: &str, start: Option<f64>, description: &str) -> ScalarVariable {
    let display_unit = match unit {
        "rad" => Some("deg".to_string()),
        "Pa" => Some("bar".to_string()),
        "K" => Some("degC".to_string()),
        _ => None,
    };
    let attrs = RealAttrs { unit: (!unit.is_empty()).then(|| unit.to_string()), display_unit, start, ..Default::default() };
    variable(name, vr, causality, variability, description, VarKind::Real(attrs))
}

/// An Integer variable for a producer's variable table.
pub fn integer(name: &str, vr: u32, causality: Causality, variability: Variability, start: Option<i32>, description: &str) -> ScalarVariable {
    variable(name, vr, causality, variability, description, VarKind::Integer(IntegerAttrs { start, ..Default::default() }))
}

/// A Boolean variable for a producer's variable table.
pub fn boolean(name: &str, vr: u32, causality: Causality, variability: Variability, start: Option<bool>, description: &str) -> ScalarVariable {
    variable(name, vr, causality, variability, description, VarKind::Boolean(BooleanAttrs { start, ..Default::default() }))
}

impl ModelDescription {
    /// A Co-Simulation description with the capabilities our export layer provides.
    pub fn co_simulation_fmu(model_name: &str, model_identifier: &str, description: &str, version: &str) -> Self {
        ModelDescription {
            fmi_version: "2.0".into(),
            model_name: model_name.into(),
            description: Some(description.into()),
            version: Some(version.into()),
            author: Some("riser-cosim developers".into()),
            generation_tool: Some(format!("riser-cosim fmi2 {}", env!("CARGO_PKG_VERSION"))),
            variable_naming_convention: Some("structured".into()),
            number_of_event_indicators: Some(0),
            co_simulation: Some(CoSimulation {
                model_identifier: model_identifier.into(),
                can_handle_variable_communication_step_size: true,
                can_get_and_set_fmu_state: true,
                can_serialize_fmu_state: true,
                ..Default::default()
            }),
            log_categories: ["logEvents", "logStatusWarning", "logStatusDiscard", "logStatusError", "logStatusFatal", "logAll"]
                .iter()
                .map(|n| LogCategory { name: n.to_string(), description: None })
                .collect(),
            ..Default::default()
        }
    }

    /// Complete a producer's description: unit definitions for the units used, the ModelStructure
    /// (Outputs; InitialUnknowns = outputs with initial approx/calculated and calculated parameters,
    /// FMI 2.0 section 2.2.8) without `dependencies` (each unknown "depends on all knowns"), and a
    /// GUID derived from the interface so that it changes whenever the interface does.
    ///
    /// Without a unit table ([`finish_with`](Self::finish_with)) the unit definitions name the
    /// units only.
    pub fn finish(self) -> Self {
        self.finish_structure(None, &|_| None)
    }

    /// [`finish`](Self::finish) with the exact ModelStructure: `feedthrough` lists, by name, each
    /// output that depends on inputs at the same communication point and those inputs; every
    /// output not listed depends on no input (`dependencies=""`). InitialUnknowns depend on
    /// every parameter (the start state is computed from them) and on the feedthrough inputs of
    /// the output; a calculated parameter depends on the parameters only. All kinds "dependent".
    ///
    /// Panics when `feedthrough` names a variable that is not an output, an input that is not an
    /// input, or an output twice (a producer's table error, caught by its description test).
    pub fn finish_with_feedthrough(self, feedthrough: &[(&str, &[&str])]) -> Self {
        self.finish_with(Some(feedthrough), &|_| None)
    }

    /// [`finish`](Self::finish) (`feedthrough` None) or
    /// [`finish_with_feedthrough`](Self::finish_with_feedthrough), with the base units and display
    /// units of `units` in the unit definitions.
    pub fn finish_with(self, feedthrough: Option<&[(&str, &[&str])]>, units: UnitTable) -> Self {
        let Some(feedthrough) = feedthrough else { return self.finish_structure(None, units) };
        let index = |name: &str| self.model_variables.iter().position(|v| v.name == name).map(|k| k as u32 + 1);
        let mut deps: std::collections::HashMap<u32, Vec<u32>> = std::collections::HashMap::new();
        for (out, inputs) in feedthrough {
            let o = index(out).filter(|&i| self.model_variables[i as usize - 1].causality == Causality::Output);
            let o = o.unwrap_or_else(|| panic!("feedthrough names '{out}', which is not an output"));
            let mut list: Vec<u32> = inputs
                .iter()
                .map(|n| {
                    index(n)
                        .filter(|&i| self.model_variables[i as usize - 1].causality == Causality::Input)
                        .unwrap_or_else(|| panic!("feedthrough of '{out}' names '{n}', which is not an input"))
                })
                .collect();
            list.sort_unstable();
            list.dedup();
            assert!(deps.insert(o, list).is_none(), "feedthrough lists '{out}' twice");
        }
        self.finish_structure(Some(&deps), units)
    }

    fn finish_structure(mut self, feedthrough: Option<&std::collections::HashMap<u32, Vec<u32>>>, known_unit: UnitTable) -> Self {
        let mut units: Vec<String> = Vec::new();
        for v in &self.model_variables {
            if let Some(u) = v.unit() {
                if !units.iter().any(|x| x == u) {
                    units.push(u.to_string());
                }
            }
        }
        units.sort();
        self.unit_definitions = units
            .into_iter()
            .map(|u| match known_unit(u.as_str()) {
                Some((b, d)) => Unit { name: u, base_unit: Some(b), display_units: d },
                None => Unit { name: u, base_unit: None, display_units: vec![] },
            })
            .collect();
        // Drop display units that the unit definitions do not offer.
        let offered: std::collections::HashMap<String, Vec<String>> =
            self.unit_definitions.iter().map(|u| (u.name.clone(), u.display_units.iter().map(|d| d.name.clone()).collect())).collect();
        for v in &mut self.model_variables {
            if let VarKind::Real(a) = &mut v.kind {
                if let (Some(u), Some(d)) = (&a.unit, &a.display_unit) {
                    if !offered.get(u).map(|l| l.contains(d)).unwrap_or(false) {
                        a.display_unit = None;
                    }
                }
            }
        }
        let mut outputs = Vec::new();
        let mut initial = Vec::new();
        let parameters: Vec<u32> =
            (1..=self.model_variables.len() as u32).filter(|&i| self.model_variables[i as usize - 1].causality == Causality::Parameter).collect();
        let unknown = |index: u32, list: Option<Vec<u32>>| {
            let kinds = list.as_ref().map(|l| vec!["dependent".to_string(); l.len()]);
            Unknown { index, dependencies: list, dependencies_kind: kinds }
        };
        for (k, v) in self.model_variables.iter().enumerate() {
            let idx = k as u32 + 1;
            let inputs = feedthrough.map(|f| f.get(&idx).cloned().unwrap_or_default());
            let with_parameters = |inputs: &Option<Vec<u32>>| {
                inputs.as_ref().map(|i| {
                    let mut l: Vec<u32> = parameters.iter().chain(i).copied().collect();
                    l.sort_unstable();
                    l
                })
            };
            if v.causality == Causality::Output {
                if matches!(v.effective_initial(), Some(Initial::Approx) | Some(Initial::Calculated)) {
                    initial.push(unknown(idx, with_parameters(&inputs)));
                }
                outputs.push(unknown(idx, inputs));
            } else if v.causality == Causality::CalculatedParameter {
                initial.push(unknown(idx, with_parameters(&feedthrough.map(|_| vec![]))));
            }
        }
        self.model_structure = ModelStructure { outputs, derivatives: vec![], initial_unknowns: initial };
        self.guid = String::new();
        let h1 = fnv1a(self.to_xml().as_bytes(), 0xcbf29ce484222325);
        let h2 = fnv1a(self.to_xml().as_bytes(), 0x84222325cbf29ce4);
        self.guid = format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            (h1 >> 32) as u32,
            (h1 >> 16) as u16,
            h1 as u16,
            (h2 >> 48) as u16,
            h2 & 0xffff_ffff_ffff
        );
        self
    }
}

fn fnv1a(bytes: &[u8], seed: u64) -> u64 {
    let mut h = seed;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

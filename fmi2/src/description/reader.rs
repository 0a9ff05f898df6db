//! The reader: modelDescription.xml text to the data model. It keeps everything the writer writes
//! (a round-trip test checks it) and tolerates what valid third-party files contain: vendor
//! annotations, attributes and elements it does not use are skipped.

use super::*;
use crate::xml::Element;

impl ModelDescription {
    /// Read a modelDescription.xml.
    pub fn from_xml(text: &str) -> Result<Self, DescriptionError> {
        let root = Element::parse(text)?;
        Self::from_element(&root)
    }

    pub fn from_element(root: &Element) -> Result<Self, DescriptionError> {
        if root.local_name() != "fmiModelDescription" {
            return invalid(format!("the root element is <{}>, expected <fmiModelDescription>", root.name));
        }
        let req = |k: &str| -> Result<String, DescriptionError> {
            root.get(k).map(str::to_string).ok_or_else(|| DescriptionError::Invalid(format!("<fmiModelDescription> has no '{}' attribute", k)))
        };
        let opt = |k: &str| root.get(k).map(str::to_string);
        let mut md = ModelDescription {
            fmi_version: req("fmiVersion")?,
            model_name: req("modelName")?,
            guid: req("guid")?,
            description: opt("description"),
            author: opt("author"),
            version: opt("version"),
            copyright: opt("copyright"),
            license: opt("license"),
            generation_tool: opt("generationTool"),
            generation_date_and_time: opt("generationDateAndTime"),
            variable_naming_convention: opt("variableNamingConvention"),
            number_of_event_indicators: parse_opt(root, "numberOfEventIndicators", "fmiModelDescription")?,
            ..Default::default()
        };
        if let Some(me) = root.first("ModelExchange") {
            md.model_exchange = Some(ModelExchange { model_identifier: attr_req(me, "modelIdentifier")? });
        }
        if let Some(cs) = root.first("CoSimulation") {
            let b = |k: &str| -> Result<bool, DescriptionError> { Ok(parse_opt_bool(cs, k, "CoSimulation")?.unwrap_or(false)) };
            md.co_simulation = Some(CoSimulation {
                model_identifier: attr_req(cs, "modelIdentifier")?,
                needs_execution_tool: b("needsExecutionTool")?,
                can_handle_variable_communication_step_size: b("canHandleVariableCommunicationStepSize")?,
                can_interpolate_inputs: b("canInterpolateInputs")?,
                max_output_derivative_order: parse_opt(cs, "maxOutputDerivativeOrder", "CoSimulation")?.unwrap_or(0),
                can_run_asynchronuously: b("canRunAsynchronuously")?,
                can_be_instantiated_only_once_per_process: b("canBeInstantiatedOnlyOncePerProcess")?,
                can_not_use_memory_management_functions: b("canNotUseMemoryManagementFunctions")?,
                can_get_and_set_fmu_state: b("canGetAndSetFMUstate")?,
                can_serialize_fmu_state: b("canSerializeFMUstate")?,
                provides_directional_derivative: b("providesDirectionalDerivative")?,
            });
        }
        if let Some(ud) = root.first("UnitDefinitions") {
            for u in ud.children_named("Unit") {
                let base_unit = match u.first("BaseUnit") {
                    Some(b) => {
                        let i = |k: &str| -> Result<i32, DescriptionError> { Ok(parse_opt(b, k, "BaseUnit")?.unwrap_or(0)) };
                        Some(BaseUnit {
                            kg: i("kg")?,
                            m: i("m")?,
                            s: i("s")?,
                            a: i("A")?,
                            k: i("K")?,
                            mol: i("mol")?,
                            cd: i("cd")?,
                            rad: i("rad")?,
                            factor: parse_opt(b, "factor", "BaseUnit")?.unwrap_or(1.0),
                            offset: parse_opt(b, "offset", "BaseUnit")?.unwrap_or(0.0),
                        })
                    }
                    None => None,
                };
                let mut display_units = Vec::new();
                for d in u.children_named("DisplayUnit") {
                    display_units.push(DisplayUnit {
                        name: attr_req(d, "name")?,
                        factor: parse_opt(d, "factor", "DisplayUnit")?.unwrap_or(1.0),
                        offset: parse_opt(d, "offset", "DisplayUnit")?.unwrap_or(0.0),
                    });
                }
                md.unit_definitions.push(Unit { name: attr_req(u, "name")?, base_unit, display_units });
            }
        }
        if let Some(td) = root.first("TypeDefinitions") {
            for t in td.children_named("SimpleType") {
                let name = attr_req(t, "name")?;
                let Some(k) = t.children.iter().find(|c| matches!(c.local_name(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration")) else {
                    return invalid(format!("SimpleType '{}' has no type element", name));
                };
                let mut kel = k.clone();
                if kel.local_name() == "Enumeration" {
                    kel.attrs.push(("declaredType".into(), name.clone()));
                }
                let kind = parse_kind(&kel, &name)?;
                let mut items = Vec::new();
                for it in k.children_named("Item") {
                    items.push((attr_req(it, "name")?, parse_req(it, "value", "Item")?, it.get("description").map(str::to_string)));
                }
                md.type_definitions.push(SimpleType { name, description: t.get("description").map(str::to_string), kind, items });
            }
        }
        if let Some(lc) = root.first("LogCategories") {
            for c in lc.children_named("Category") {
                md.log_categories.push(LogCategory { name: attr_req(c, "name")?, description: c.get("description").map(str::to_string) });
            }
        }
        if let Some(de) = root.first("DefaultExperiment") {
            md.default_experiment = Some(DefaultExperiment {
                start_time: parse_opt(de, "startTime", "DefaultExperiment")?,
                stop_time: parse_opt(de, "stopTime", "DefaultExperiment")?,
                tolerance: parse_opt(de, "tolerance", "DefaultExperiment")?,
                step_size: parse_opt(de, "stepSize", "DefaultExperiment")?,
            });
        }
        let Some(mv) = root.first("ModelVariables") else {
            return invalid("there is no <ModelVariables> element");
        };
        for v in mv.children_named("ScalarVariable") {
            let name = attr_req(v, "name")?;
            let ctx = format!("variable '{}'", name);
            let causality = match v.get("causality") {
                Some(s) => s.parse().map_err(|e: String| DescriptionError::Invalid(format!("{}: {}", ctx, e)))?,
                None => Causality::Local,
            };
            let variability = match v.get("variability") {
                Some(s) => s.parse().map_err(|e: String| DescriptionError::Invalid(format!("{}: {}", ctx, e)))?,
                None => Variability::Continuous,
            };
            let initial = match v.get("initial") {
                Some(s) => Some(s.parse().map_err(|e: String| DescriptionError::Invalid(format!("{}: {}", ctx, e)))?),
                None => None,
            };
            let Some(k) = v.children.iter().find(|c| matches!(c.local_name(), "Real" | "Integer" | "Boolean" | "String" | "Enumeration")) else {
                return invalid(format!("{} has no type element (Real, Integer, Boolean, String or Enumeration)", ctx));
            };
            md.model_variables.push(ScalarVariable {
                value_reference: parse_req(v, "valueReference", &ctx)?,
                description: v.get("description").map(str::to_string),
                causality,
                variability,
                initial,
                can_handle_multiple_set_per_time_instant: parse_opt_bool(v, "canHandleMultipleSetPerTimeInstant", &ctx)?,
                kind: parse_kind(k, &name)?,
                name,
            });
        }
        if let Some(ms) = root.first("ModelStructure") {
            let list = |n: &str| -> Result<Vec<Unknown>, DescriptionError> {
                let mut out = Vec::new();
                if let Some(e) = ms.first(n) {
                    for u in e.children_named("Unknown") {
                        let deps = match u.get("dependencies") {
                            Some(s) => Some(
                                s.split_whitespace()
                                    .map(|t| t.parse::<u32>().map_err(|_| DescriptionError::Invalid(format!("ModelStructure/{}: bad dependency index '{}'", n, t))))
                                    .collect::<Result<Vec<_>, _>>()?,
                            ),
                            None => None,
                        };
                        out.push(Unknown {
                            index: parse_req(u, "index", &format!("ModelStructure/{}", n))?,
                            dependencies: deps,
                            dependencies_kind: u.get("dependenciesKind").map(|s| s.split_whitespace().map(str::to_string).collect()),
                        });
                    }
                }
                Ok(out)
            };
            md.model_structure = ModelStructure { outputs: list("Outputs")?, derivatives: list("Derivatives")?, initial_unknowns: list("InitialUnknowns")? };
        }
        Ok(md)
    }
}

fn attr_req(el: &Element, k: &str) -> Result<String, DescriptionError> {
    el.get(k).map(str::to_string).ok_or_else(|| DescriptionError::Invalid(format!("<{}> has no '{}' attribute", el.name, k)))
}

fn parse_opt<T: FromStr>(el: &Element, k: &str, ctx: &str) -> Result<Option<T>, DescriptionError> {
    match el.get(k) {
        None => Ok(None),
        Some(s) => s
            .trim()
            .parse::<T>()
            .map(Some)
            .map_err(|_| DescriptionError::Invalid(format!("{}: attribute {}=\"{}\" is not a valid value", ctx, k, s))),
    }
}

/// An xs:boolean: `true`, `false`, `1` or `0` (XML Schema Part 2, 3.2.2), whitespace collapsed.
fn parse_opt_bool(el: &Element, k: &str, ctx: &str) -> Result<Option<bool>, DescriptionError> {
    match el.get(k).map(str::trim) {
        None => Ok(None),
        Some("true" | "1") => Ok(Some(true)),
        Some("false" | "0") => Ok(Some(false)),
        Some(s) => Err(DescriptionError::Invalid(format!("{}: attribute {}=\"{}\" is not an xs:boolean (true, false, 1 or 0)", ctx, k, s))),
    }
}

fn parse_req<T: FromStr>(el: &Element, k: &str, ctx: &str) -> Result<T, DescriptionError> {
    parse_opt(el, k, ctx)?.ok_or_else(|| DescriptionError::Invalid(format!("{}: the required attribute '{}' is missing", ctx, k)))
}

fn parse_kind(k: &Element, var: &str) -> Result<VarKind, DescriptionError> {
    let ctx = format!("variable '{}'", var);
    let s = |n: &str| k.get(n).map(str::to_string);
    Ok(match k.local_name() {
        "Real" => VarKind::Real(RealAttrs {
            declared_type: s("declaredType"),
            quantity: s("quantity"),
            unit: s("unit"),
            display_unit: s("displayUnit"),
            relative_quantity: parse_opt_bool(k, "relativeQuantity", &ctx)?,
            min: parse_opt(k, "min", &ctx)?,
            max: parse_opt(k, "max", &ctx)?,
            nominal: parse_opt(k, "nominal", &ctx)?,
            unbounded: parse_opt_bool(k, "unbounded", &ctx)?,
            start: parse_opt(k, "start", &ctx)?,
            derivative: parse_opt(k, "derivative", &ctx)?,
            reinit: parse_opt_bool(k, "reinit", &ctx)?,
        }),
        "Integer" => VarKind::Integer(IntegerAttrs {
            declared_type: s("declaredType"),
            quantity: s("quantity"),
            min: parse_opt(k, "min", &ctx)?,
            max: parse_opt(k, "max", &ctx)?,
            start: parse_opt(k, "start", &ctx)?,
        }),
        "Boolean" => VarKind::Boolean(BooleanAttrs {
            declared_type: s("declaredType"),
            start: parse_opt_bool(k, "start", &ctx)?,
        }),
        "String" => VarKind::String(StringAttrs { declared_type: s("declaredType"), start: s("start") }),
        "Enumeration" => VarKind::Enumeration(EnumerationAttrs {
            declared_type: s("declaredType").ok_or_else(|| DescriptionError::Invalid(format!("{}: Enumeration needs declaredType", ctx)))?,
            quantity: s("quantity"),
            min: parse_opt(k, "min", &ctx)?,
            max: parse_opt(k, "max", &ctx)?,
            start: parse_opt(k, "start", &ctx)?,
        }),
        other => return invalid(format!("{}: unknown type element <{}>", ctx, other)),
    })
}

//! The writer: a description as an element tree and as modelDescription.xml text.

use super::*;
use crate::xml::Element;

/// Shortest round-tripping text of a float (Rust's `Display` for f64 is shortest-exact).
fn num(v: f64) -> String {
    if v.is_finite() && v == v.trunc() && v.abs() < 1e15 {
        format!("{:.1}", v)
    } else {
        format!("{}", v)
    }
}

fn real_attrs_el(mut el: Element, a: &RealAttrs) -> Element {
    el = el
        .attr_opt("declaredType", a.declared_type.as_ref())
        .attr_opt("quantity", a.quantity.as_ref())
        .attr_opt("unit", a.unit.as_ref())
        .attr_opt("displayUnit", a.display_unit.as_ref())
        .attr_opt("relativeQuantity", a.relative_quantity)
        .attr_opt("min", a.min.map(num))
        .attr_opt("max", a.max.map(num))
        .attr_opt("nominal", a.nominal.map(num))
        .attr_opt("unbounded", a.unbounded)
        .attr_opt("start", a.start.map(num))
        .attr_opt("derivative", a.derivative)
        .attr_opt("reinit", a.reinit);
    el
}

fn kind_el(k: &VarKind) -> Element {
    let el = Element::new(k.element_name());
    match k {
        VarKind::Real(a) => real_attrs_el(el, a),
        VarKind::Integer(a) => el
            .attr_opt("declaredType", a.declared_type.as_ref())
            .attr_opt("quantity", a.quantity.as_ref())
            .attr_opt("min", a.min)
            .attr_opt("max", a.max)
            .attr_opt("start", a.start),
        VarKind::Boolean(a) => el.attr_opt("declaredType", a.declared_type.as_ref()).attr_opt("start", a.start),
        VarKind::String(a) => el.attr_opt("declaredType", a.declared_type.as_ref()).attr_opt("start", a.start.as_ref()),
        VarKind::Enumeration(a) => el
            .attr("declaredType", &a.declared_type)
            .attr_opt("quantity", a.quantity.as_ref())
            .attr_opt("min", a.min)
            .attr_opt("max", a.max)
            .attr_opt("start", a.start),
    }
}

fn unknown_el(u: &Unknown) -> Element {
    let join = |v: &Vec<u32>| v.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(" ");
    Element::new("Unknown")
        .attr("index", u.index)
        .attr_opt("dependencies", u.dependencies.as_ref().map(join))
        .attr_opt("dependenciesKind", u.dependencies_kind.as_ref().map(|v| v.join(" ")))
}

impl ModelDescription {
    /// The document as an element tree.
    pub fn to_element(&self) -> Element {
        let mut root = Element::new("fmiModelDescription")
            .attr("fmiVersion", &self.fmi_version)
            .attr("modelName", &self.model_name)
            .attr("guid", &self.guid)
            .attr_opt("description", self.description.as_ref())
            .attr_opt("author", self.author.as_ref())
            .attr_opt("version", self.version.as_ref())
            .attr_opt("copyright", self.copyright.as_ref())
            .attr_opt("license", self.license.as_ref())
            .attr_opt("generationTool", self.generation_tool.as_ref())
            .attr_opt("generationDateAndTime", self.generation_date_and_time.as_ref())
            .attr_opt("variableNamingConvention", self.variable_naming_convention.as_ref())
            .attr_opt("numberOfEventIndicators", self.number_of_event_indicators);
        if let Some(me) = &self.model_exchange {
            root = root.child(Element::new("ModelExchange").attr("modelIdentifier", &me.model_identifier));
        }
        if let Some(cs) = &self.co_simulation {
            root = root.child(
                Element::new("CoSimulation")
                    .attr("modelIdentifier", &cs.model_identifier)
                    .attr("needsExecutionTool", cs.needs_execution_tool)
                    .attr("canHandleVariableCommunicationStepSize", cs.can_handle_variable_communication_step_size)
                    .attr("canInterpolateInputs", cs.can_interpolate_inputs)
                    .attr("maxOutputDerivativeOrder", cs.max_output_derivative_order)
                    .attr("canRunAsynchronuously", cs.can_run_asynchronuously)
                    .attr("canBeInstantiatedOnlyOncePerProcess", cs.can_be_instantiated_only_once_per_process)
                    .attr("canNotUseMemoryManagementFunctions", cs.can_not_use_memory_management_functions)
                    .attr("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state)
                    .attr("canSerializeFMUstate", cs.can_serialize_fmu_state)
                    .attr("providesDirectionalDerivative", cs.provides_directional_derivative),
            );
        }
        if !self.unit_definitions.is_empty() {
            let mut ud = Element::new("UnitDefinitions");
            for u in &self.unit_definitions {
                let mut ue = Element::new("Unit").attr("name", &u.name);
                if let Some(b) = &u.base_unit {
                    let mut be = Element::new("BaseUnit");
                    for (n, v) in [("kg", b.kg), ("m", b.m), ("s", b.s), ("A", b.a), ("K", b.k), ("mol", b.mol), ("cd", b.cd), ("rad", b.rad)] {
                        if v != 0 {
                            be = be.attr(n, v);
                        }
                    }
                    if b.factor != 1.0 {
                        be = be.attr("factor", num(b.factor));
                    }
                    if b.offset != 0.0 {
                        be = be.attr("offset", num(b.offset));
                    }
                    ue = ue.child(be);
                }
                for d in &u.display_units {
                    let mut de = Element::new("DisplayUnit").attr("name", &d.name);
                    if d.factor != 1.0 {
                        de = de.attr("factor", num(d.factor));
                    }
                    if d.offset != 0.0 {
                        de = de.attr("offset", num(d.offset));
                    }
                    ue = ue.child(de);
                }
                ud = ud.child(ue);
            }
            root = root.child(ud);
        }
        if !self.type_definitions.is_empty() {
            let mut td = Element::new("TypeDefinitions");
            for t in &self.type_definitions {
                let mut k = kind_el(&t.kind);
                k.attrs.retain(|(n, _)| n != "declaredType" && n != "start");
                for (name, value, desc) in &t.items {
                    k = k.child(Element::new("Item").attr("name", name).attr("value", value).attr_opt("description", desc.as_ref()));
                }
                td = td.child(Element::new("SimpleType").attr("name", &t.name).attr_opt("description", t.description.as_ref()).child(k));
            }
            root = root.child(td);
        }
        if !self.log_categories.is_empty() {
            let mut lc = Element::new("LogCategories");
            for c in &self.log_categories {
                lc = lc.child(Element::new("Category").attr("name", &c.name).attr_opt("description", c.description.as_ref()));
            }
            root = root.child(lc);
        }
        if let Some(de) = &self.default_experiment {
            root = root.child(
                Element::new("DefaultExperiment")
                    .attr_opt("startTime", de.start_time.map(num))
                    .attr_opt("stopTime", de.stop_time.map(num))
                    .attr_opt("tolerance", de.tolerance.map(num))
                    .attr_opt("stepSize", de.step_size.map(num)),
            );
        }
        let mut mv = Element::new("ModelVariables");
        for v in &self.model_variables {
            let mut ve = Element::new("ScalarVariable").attr("name", &v.name).attr("valueReference", v.value_reference);
            ve = ve.attr_opt("description", v.description.as_ref());
            if v.causality != Causality::Local {
                ve = ve.attr("causality", v.causality);
            }
            if v.variability != Variability::Continuous {
                ve = ve.attr("variability", v.variability);
            }
            ve = ve
                .attr_opt("initial", v.initial)
                .attr_opt("canHandleMultipleSetPerTimeInstant", v.can_handle_multiple_set_per_time_instant);
            mv = mv.child(ve.child(kind_el(&v.kind)));
        }
        root = root.child(mv);
        let ms = &self.model_structure;
        let mut mse = Element::new("ModelStructure");
        for (name, list) in [("Outputs", &ms.outputs), ("Derivatives", &ms.derivatives), ("InitialUnknowns", &ms.initial_unknowns)] {
            if !list.is_empty() {
                let mut e = Element::new(name);
                for u in list {
                    e = e.child(unknown_el(u));
                }
                mse = mse.child(e);
            }
        }
        root.child(mse)
    }

    /// The modelDescription.xml text.
    pub fn to_xml(&self) -> String {
        self.to_element().to_document()
    }

}

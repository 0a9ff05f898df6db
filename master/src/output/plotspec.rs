//! A plot description: which figures `cosim plot` draws, their panels and series. It belongs to
//! the system, not to the master: it is written in the system file's master annotation, either
//! inline or in a file of its own, and `cosim run` copies it into run.json, from where
//! `cosim plot` reads it.
//!
//! ```xml
//! <cosim:Plots source="plots/riser-figures.xml"/>            <!-- or inline: -->
//! <cosim:Plots>
//!   <cosim:Marker variable="riser.disconnected" label="disconnect"/>
//!   <cosim:Figure file="fig_b_tensioner.png">
//!     <cosim:Panel title="Pressures (absolute)" unit="bar">
//!       <cosim:Series variable="tensioner.hpv.p" label="HPV" scale="1e-5"/>
//!     </cosim:Panel>
//!   </cosim:Figure>
//! </cosim:Plots>
//! ```
//!
//! A series plots `value·scale + offset`. A marker draws a labelled vertical line where its
//! variable first exceeds 0.5 (a Boolean becoming true). A panel with `robust="true"` sets its
//! axis from the 0.5 and 99.5 percentiles, so that a short spike does not flatten the rest, and
//! says in its title how far the clipped peaks go.

use fmi2::xml::Element;
use serde::{Deserialize, Serialize};

/// Every figure of a system.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PlotSpec {
    pub markers: Vec<Marker>,
    pub figures: Vec<Figure>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Marker {
    pub variable: String,
    pub label: String,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Figure {
    /// PNG file name in the results directory (one path component).
    pub file: String,
    pub panels: Vec<Panel>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Panel {
    pub title: String,
    pub unit: String,
    #[serde(default)]
    pub robust: bool,
    pub series: Vec<Series>,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Series {
    pub variable: String,
    pub label: String,
    pub scale: f64,
    pub offset: f64,
}

fn num(el: &Element, k: &str, default: f64) -> Result<f64, String> {
    match el.get(k) {
        None => Ok(default),
        Some(v) => v.trim().parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| format!("<{}> {k}=\"{v}\" is not a finite number", el.name)),
    }
}

fn req<'a>(el: &'a Element, k: &str) -> Result<&'a str, String> {
    el.get(k).ok_or_else(|| format!("<{}> needs the attribute {k}", el.name))
}

impl PlotSpec {
    /// Reads the children of a `<cosim:Plots>` element (namespace prefixes are not checked:
    /// the element is inside our own annotation).
    pub fn from_element(el: &Element) -> Result<PlotSpec, String> {
        let mut spec = PlotSpec::default();
        for c in &el.children {
            match c.local_name() {
                "Marker" => spec.markers.push(Marker { variable: req(c, "variable")?.into(), label: c.get("label").unwrap_or("").into() }),
                "Figure" => {
                    let file = req(c, "file")?.to_string();
                    let ok = !file.is_empty()
                        && file.ends_with(".png")
                        && file.chars().all(|ch| ch.is_ascii_alphanumeric() || matches!(ch, '-' | '_' | '.'))
                        && !file.starts_with('.');
                    if !ok {
                        return Err(format!("<Figure file=\"{file}\">: the file must be a plain name ending in .png (letters, digits, '-', '_', '.')"));
                    }
                    let mut panels = Vec::new();
                    for p in c.children_named("Panel") {
                        let mut series = Vec::new();
                        for s in p.children_named("Series") {
                            let variable = req(s, "variable")?.to_string();
                            series.push(Series {
                                label: s.get("label").unwrap_or(&variable).to_string(),
                                variable,
                                scale: num(s, "scale", 1.0)?,
                                offset: num(s, "offset", 0.0)?,
                            });
                        }
                        panels.push(Panel {
                            title: p.get("title").unwrap_or("").into(),
                            unit: p.get("unit").unwrap_or("").into(),
                            robust: matches!(p.get("robust"), Some("true" | "1")),
                            series,
                        });
                    }
                    spec.figures.push(Figure { file, panels });
                }
                _ => {}
            }
        }
        Ok(spec)
    }

    /// The generic description for results without one: every column (at most `max`) in its
    /// own panel of `all.png`.
    pub fn every_column(headers: &[String], max: usize) -> PlotSpec {
        let panels = headers
            .iter()
            .skip(1)
            .take(max)
            .map(|h| Panel { title: h.clone(), unit: String::new(), robust: false, series: vec![Series { variable: h.clone(), label: h.clone(), scale: 1.0, offset: 0.0 }] })
            .collect();
        PlotSpec { markers: vec![], figures: vec![Figure { file: "all.png".into(), panels }] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_figures_panels_series_and_markers() {
        let xml = r#"<cosim:Plots xmlns:cosim="urn:x"><cosim:Marker variable="a.b" label="release"/>
            <cosim:Figure file="f.png"><cosim:Panel title="T" unit="°C" robust="true">
            <cosim:Series variable="x.T" label="T" offset="-273.15"/></cosim:Panel></cosim:Figure></cosim:Plots>"#;
        let s = PlotSpec::from_element(&Element::parse(xml).unwrap()).unwrap();
        assert_eq!(s.markers, vec![Marker { variable: "a.b".into(), label: "release".into() }]);
        let p = &s.figures[0].panels[0];
        assert!(p.robust && p.unit == "°C");
        assert_eq!(p.series[0], Series { variable: "x.T".into(), label: "T".into(), scale: 1.0, offset: -273.15 });
    }

    #[test]
    fn figure_file_must_be_a_plain_png_name() {
        for bad in ["../x.png", "/tmp/x.png", "a/b.png", "x.svg", ".png", ""] {
            let xml = format!(r#"<Plots><Figure file="{bad}"/></Plots>"#);
            assert!(PlotSpec::from_element(&Element::parse(&xml).unwrap()).is_err(), "{bad}");
        }
    }
}

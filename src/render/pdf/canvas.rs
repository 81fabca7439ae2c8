//! Drawing primitives for one PDF page, in millimetres from the top-left corner:
//! text in the embedded DejaVu faces (measured with their own metrics), filled
//! rectangles, rules and images. Also word wrapping by measured width.
//!
//! A character a face cannot draw is recorded, not drawn as a blank box; the renderer
//! turns it into an error after the page is built.

use printpdf::{
    Color, CurTransMat, FontId, Line, LinePoint, Op, PaintMode, PdfFontHandle, Point, Pt, Rect,
    TextItem, WindingOrder, XObjectId, XObjectTransform,
};

use crate::render::layout::{Align, MM_PER_PT};

/// The four embedded faces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Face {
    /// DejaVu Sans.
    Regular,
    /// DejaVu Sans Bold.
    Bold,
    /// DejaVu Sans Condensed (the chart table).
    Condensed,
    /// DejaVu Sans Condensed Bold.
    CondensedBold,
}

impl Face {
    /// Every face, in resource order.
    pub(crate) const ALL: [Face; 4] = [
        Face::Regular,
        Face::Bold,
        Face::Condensed,
        Face::CondensedBold,
    ];

    /// The TrueType bytes from the `dejavu` crate.
    pub(crate) fn bytes(self) -> &'static [u8] {
        match self {
            Face::Regular => dejavu::sans::regular(),
            Face::Bold => dejavu::sans::bold(),
            Face::Condensed => dejavu::sans_condensed::regular(),
            Face::CondensedBold => dejavu::sans_condensed::bold(),
        }
    }

    /// Fixed PDF resource name; its first six letters are also the subset tag, so
    /// they are six capitals and never random.
    pub(crate) fn resource_id(self) -> FontId {
        let name = match self {
            Face::Regular => "RRDJVR",
            Face::Bold => "RRDJVB",
            Face::Condensed => "RRDJCR",
            Face::CondensedBold => "RRDJCB",
        };
        FontId(name.to_string())
    }
}

/// An embedded face that does not parse (see [`Metrics::load`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("embedded font {face:?} does not parse: {error}")]
pub(crate) struct FontError {
    face: Face,
    error: ttf_parser::FaceParsingError,
}

/// Glyph metrics of the four faces.
pub(crate) struct Metrics {
    faces: Vec<(Face, ttf_parser::Face<'static>)>,
}

impl Metrics {
    /// Parses the embedded faces.
    pub(crate) fn load() -> Result<Self, FontError> {
        let mut faces = Vec::new();
        for face in Face::ALL {
            let parsed = ttf_parser::Face::parse(face.bytes(), 0)
                .map_err(|error| FontError { face, error })?;
            faces.push((face, parsed));
        }
        Ok(Self { faces })
    }

    fn face(&self, face: Face) -> Option<&ttf_parser::Face<'static>> {
        self.faces.iter().find(|(f, _)| *f == face).map(|(_, p)| p)
    }

    /// Advance width of `text` at `size_pt`, mm (no kerning, as printpdf sets it).
    pub(crate) fn width_mm(&self, text: &str, face: Face, size_pt: f64) -> f64 {
        let Some(f) = self.face(face) else { return 0.0 };
        let upm = f64::from(f.units_per_em());
        let units: f64 = text
            .chars()
            .map(|c| {
                f.glyph_index(c)
                    .and_then(|g| f.glyph_hor_advance(g))
                    .map_or(0.0, f64::from)
            })
            .sum();
        units / upm * size_pt * MM_PER_PT
    }

    /// The first character of `text` that `face` has no glyph for.
    pub(crate) fn missing_glyph(&self, text: &str, face: Face) -> Option<char> {
        let f = self.face(face)?;
        text.chars()
            .find(|&c| !c.is_control() && f.glyph_index(c).is_none())
    }

    /// Splits `text` into lines no wider than `width_mm`, breaking at ASCII spaces
    /// only (a no-break space U+00A0 holds words together), and never between a number
    /// and its unit ("0.15 s", "48.57 %", "4 × 9.8 m", "> 3.5 m/s": see [`binds`]); a
    /// word wider than the line stands alone on its line.
    pub(crate) fn wrap(&self, text: &str, face: Face, size_pt: f64, width_mm: f64) -> Vec<String> {
        let mut lines = Vec::new();
        let mut line = String::new();
        for word in unbreakable(text) {
            let candidate = if line.is_empty() {
                word.clone()
            } else {
                format!("{line} {word}")
            };
            if line.is_empty() || self.width_mm(&candidate, face, size_pt) <= width_mm {
                line = candidate;
            } else {
                lines.push(std::mem::replace(&mut line, word));
            }
        }
        if !line.is_empty() {
            lines.push(line);
        }
        lines
    }
}

/// Units a number is never parted from at a line break.
const UNITS: [&str; 22] = [
    "%", "s", "m", "m/s", "K", "kN", "N", "kg", "lb", "G", "°C", "°F", "°", "ft", "mm", "m²",
    "kPa", "km", "cases", "points", "rows", "row",
];

/// Signs that stay with the number after them ("> 3.5", "× 9.8", "± 1.8").
const SIGNS: [&str; 7] = [">", "<", "≤", "≥", "=", "±", "×"];

/// Whether the line breaker keeps `next` on the line of `prev`: a unit after a number,
/// a number after a sign, a sign after a number.
fn binds(prev: &str, next: &str) -> bool {
    let ends_in_digit = prev.chars().last().is_some_and(|c| c.is_ascii_digit());
    let starts_with_digit = next
        .trim_start_matches(['(', '[', '−', '-', '+'])
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit());
    let unit = next.trim_end_matches([')', ']', ',', ';', ':', '.']);
    let last = prev.rsplit(' ').next().unwrap_or(prev);
    (ends_in_digit && (UNITS.contains(&unit) || SIGNS.contains(&next)))
        || (SIGNS.contains(&last) && starts_with_digit)
}

/// The words of `text` (split at ASCII spaces, tabs and newlines), each number joined
/// to its unit and signs as one unit of line breaking.
fn unbreakable(text: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for word in text.split([' ', '\n', '\t']).filter(|w| !w.is_empty()) {
        match out.last_mut() {
            Some(prev) if binds(prev, word) => {
                prev.push(' ');
                prev.push_str(word);
            }
            _ => out.push(word.to_string()),
        }
    }
    out
}

/// An RGB colour with channels 0–1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rgb(pub f32, pub f32, pub f32);

impl Rgb {
    pub(crate) const BLACK: Rgb = Rgb(0.0, 0.0, 0.0);
    pub(crate) const WHITE: Rgb = Rgb(1.0, 1.0, 1.0);
    pub(crate) const GREY: Rgb = Rgb(0.35, 0.35, 0.35);
    pub(crate) const RULE: Rgb = Rgb(0.72, 0.72, 0.72);
    pub(crate) const FAIL_FILL: Rgb = Rgb(0.98, 0.80, 0.80);
    pub(crate) const UNDECIDED_FILL: Rgb = Rgb(1.0, 0.90, 0.70);
    pub(crate) const HEADER_FILL: Rgb = Rgb(0.88, 0.90, 0.93);
    pub(crate) const FAIL_TEXT: Rgb = Rgb(0.70, 0.0, 0.0);

    fn color(self) -> Color {
        Color::Rgb(printpdf::Rgb::new(self.0, self.1, self.2, None))
    }
}

/// A text run to draw.
#[derive(Debug, Clone)]
pub(crate) struct TextRun<'a> {
    /// The text (one line).
    pub text: &'a str,
    /// Face.
    pub face: Face,
    /// Size, pt.
    pub size_pt: f64,
    /// Colour.
    pub color: Rgb,
    /// Horizontal squeeze, percent (100 = none).
    pub scale_percent: f64,
}

impl<'a> TextRun<'a> {
    /// Black, unscaled text.
    pub(crate) fn new(text: &'a str, face: Face, size_pt: f64) -> Self {
        Self {
            text,
            face,
            size_pt,
            color: Rgb::BLACK,
            scale_percent: 100.0,
        }
    }

    /// The same run in another colour.
    pub(crate) fn colored(self, color: Rgb) -> Self {
        Self { color, ..self }
    }
}

/// One page being drawn.
pub(crate) struct Canvas<'m> {
    metrics: &'m Metrics,
    height_mm: f64,
    ops: Vec<Op>,
    missing: Option<(char, String)>,
}

fn pt(mm: f64) -> Pt {
    Pt((mm / MM_PER_PT) as f32)
}

impl<'m> Canvas<'m> {
    /// A blank page `height_mm` tall.
    pub(crate) fn new(metrics: &'m Metrics, height_mm: f64) -> Self {
        Self {
            metrics,
            height_mm,
            ops: Vec::new(),
            missing: None,
        }
    }

    /// The metrics used to measure text.
    pub(crate) fn metrics(&self) -> &'m Metrics {
        self.metrics
    }

    fn point(&self, x_mm: f64, y_mm: f64) -> Point {
        Point {
            x: pt(x_mm),
            y: pt(self.height_mm - y_mm),
        }
    }

    /// Draws `run` with its baseline at `y_mm`, aligned at `x_mm` (left edge, centre or
    /// right edge as `align` says).
    pub(crate) fn text(&mut self, x_mm: f64, y_mm: f64, align: Align, run: &TextRun<'_>) {
        if self.missing.is_none() {
            if let Some(c) = self.metrics.missing_glyph(run.text, run.face) {
                self.missing = Some((c, run.text.to_string()));
            }
        }
        let width =
            self.metrics.width_mm(run.text, run.face, run.size_pt) * run.scale_percent / 100.0;
        let x = match align {
            Align::Left => x_mm,
            Align::Center => x_mm - width / 2.0,
            Align::Right => x_mm - width,
        };
        let scaled = (run.scale_percent - 100.0).abs() > 0.05;
        self.ops.push(Op::SaveGraphicsState);
        self.ops.push(Op::StartTextSection);
        self.ops.push(Op::SetFont {
            font: PdfFontHandle::External(run.face.resource_id()),
            size: Pt(run.size_pt as f32),
        });
        self.ops.push(Op::SetFillColor {
            col: run.color.color(),
        });
        if scaled {
            self.ops.push(Op::SetHorizontalScaling {
                percent: run.scale_percent as f32,
            });
        }
        self.ops.push(Op::SetTextCursor {
            pos: self.point(x, y_mm),
        });
        self.ops.push(Op::ShowText {
            items: vec![TextItem::Text(run.text.to_string())],
        });
        if scaled {
            self.ops.push(Op::SetHorizontalScaling { percent: 100.0 });
        }
        self.ops.push(Op::EndTextSection);
        self.ops.push(Op::RestoreGraphicsState);
    }

    /// Fills the rectangle with top-left corner (`x_mm`, `y_mm`).
    pub(crate) fn fill_rect(&mut self, x_mm: f64, y_mm: f64, w_mm: f64, h_mm: f64, color: Rgb) {
        let lower_left = self.point(x_mm, y_mm + h_mm);
        self.ops.push(Op::SaveGraphicsState);
        self.ops.push(Op::SetFillColor { col: color.color() });
        self.ops.push(Op::DrawRectangle {
            rectangle: Rect {
                x: lower_left.x,
                y: lower_left.y,
                width: pt(w_mm),
                height: pt(h_mm),
                mode: Some(PaintMode::Fill),
                winding_order: Some(WindingOrder::NonZero),
            },
        });
        self.ops.push(Op::RestoreGraphicsState);
    }

    /// A straight rule from (`x0`, `y0`) to (`x1`, `y1`), `width_pt` thick.
    pub(crate) fn rule(
        &mut self,
        (x0, y0): (f64, f64),
        (x1, y1): (f64, f64),
        width_pt: f64,
        color: Rgb,
    ) {
        let points = vec![
            LinePoint {
                p: self.point(x0, y0),
                bezier: false,
            },
            LinePoint {
                p: self.point(x1, y1),
                bezier: false,
            },
        ];
        self.ops.push(Op::SaveGraphicsState);
        self.ops.push(Op::SetOutlineColor { col: color.color() });
        self.ops.push(Op::SetOutlineThickness {
            pt: Pt(width_pt as f32),
        });
        self.ops.push(Op::DrawLine {
            line: Line {
                points,
                is_closed: false,
            },
        });
        self.ops.push(Op::RestoreGraphicsState);
    }

    /// Places image `id` (`dpi` dots per inch) with its top-left corner at (`x_mm`, `y_mm`)
    /// and `height_mm` tall.
    pub(crate) fn image(&mut self, id: &XObjectId, x_mm: f64, y_mm: f64, height_mm: f64, dpi: f64) {
        let lower_left = self.point(x_mm, y_mm + height_mm);
        self.ops.push(Op::UseXobject {
            id: id.clone(),
            transform: XObjectTransform {
                translate_x: Some(lower_left.x),
                translate_y: Some(lower_left.y),
                dpi: Some(dpi as f32),
                ..XObjectTransform::default()
            },
        });
    }

    /// The page's operations with everything drawn moved `dx_mm` to the right (the
    /// gutter of an odd page), or the first character no face could draw.
    pub(crate) fn finish_shifted(self, dx_mm: f64) -> Result<Vec<Op>, (char, String)> {
        if let Some(m) = self.missing {
            return Err(m);
        }
        if dx_mm == 0.0 {
            return Ok(self.ops);
        }
        let mut ops = Vec::with_capacity(self.ops.len() + 3);
        ops.push(Op::SaveGraphicsState);
        ops.push(Op::SetTransformationMatrix {
            matrix: CurTransMat::Translate(pt(dx_mm), Pt(0.0)),
        });
        ops.extend(self.ops);
        ops.push(Op::RestoreGraphicsState);
        Ok(ops)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The width at which `head` fits on a line but `head` plus one more word does not.
    fn just_fits(m: &Metrics, head: &str) -> f64 {
        m.width_mm(head, Face::Regular, 9.0) + 0.1
    }

    #[test]
    fn a_number_is_never_parted_from_its_unit() {
        let m = Metrics::load().expect("fonts");
        for (head, unit) in [
            ("probe 3.42 m · delay 0.15", "s"),
            ("upper bound 48.57", "%"),
            ("over the 1.00 % limit by 1.23", "points"),
            ("at 233 K (4000", "cases):"),
        ] {
            let text = format!("{head} {unit} and more");
            let lines = m.wrap(&text, Face::Regular, 9.0, just_fits(&m, head));
            for l in &lines {
                assert!(
                    !l.starts_with(unit),
                    "{unit:?} parted from its number: {lines:?}"
                );
            }
            assert_eq!(lines.join(" "), text, "the words are kept as given");
        }
    }

    #[test]
    fn a_sign_stays_with_its_number() {
        let m = Metrics::load().expect("fonts");
        let text = "P(Vi > 3.5 m/s) = 1.77 % at 4 × 9.8 m";
        for width in [10.0, 20.0, 30.0, 45.0] {
            let lines = m.wrap(text, Face::Regular, 9.0, width);
            for l in &lines {
                for bad in ["3.5", "m/s)", "1.77", "%", "9.8", "m"] {
                    assert!(!l.starts_with(&format!("{bad} ")) && l != bad, "{lines:?}");
                }
            }
        }
    }

    #[test]
    fn words_without_units_still_break() {
        let m = Metrics::load().expect("fonts");
        let lines = m.wrap("row 12 is heavy and long", Face::Regular, 9.0, 12.0);
        assert!(lines.len() > 2, "{lines:?}");
    }
}

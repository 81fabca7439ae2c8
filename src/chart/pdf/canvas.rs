//! Drawing primitives for one PDF page, in millimetres from the top-left corner:
//! text in the embedded DejaVu faces (measured with their own metrics), filled
//! rectangles, rules and images. Also word wrapping by measured width.
//!
//! A character a face cannot draw is recorded, not drawn as a blank box; the renderer
//! turns it into an error after the page is built.

use printpdf::{
    Color, FontId, Line, LinePoint, Op, PaintMode, PdfFontHandle, Point, Pt, Rect, TextItem,
    WindingOrder, XObjectId, XObjectTransform,
};

use crate::chart::layout::{Align, MM_PER_PT};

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

/// Glyph metrics of the four faces.
pub(crate) struct Metrics {
    faces: Vec<(Face, ttf_parser::Face<'static>)>,
}

impl Metrics {
    /// Parses the embedded faces.
    pub(crate) fn load() -> Result<Self, String> {
        let mut faces = Vec::new();
        for face in Face::ALL {
            let parsed = ttf_parser::Face::parse(face.bytes(), 0)
                .map_err(|e| format!("embedded font {face:?} does not parse: {e}"))?;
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
    /// only (a no-break space U+00A0 holds words together); a word wider than the
    /// line stands alone on its line.
    pub(crate) fn wrap(&self, text: &str, face: Face, size_pt: f64, width_mm: f64) -> Vec<String> {
        let mut lines = Vec::new();
        let mut line = String::new();
        for word in text.split([' ', '\n', '\t']).filter(|w| !w.is_empty()) {
            let candidate = if line.is_empty() {
                word.to_string()
            } else {
                format!("{line} {word}")
            };
            if line.is_empty() || self.width_mm(&candidate, face, size_pt) <= width_mm {
                line = candidate;
            } else {
                lines.push(std::mem::replace(&mut line, word.to_string()));
            }
        }
        if !line.is_empty() {
            lines.push(line);
        }
        lines
    }
}

/// An RGB colour with channels 0–1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rgb(pub f32, pub f32, pub f32);

impl Rgb {
    pub(crate) const BLACK: Rgb = Rgb(0.0, 0.0, 0.0);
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

    /// The page's operations, or the first character no face could draw.
    pub(crate) fn finish(self) -> Result<Vec<Op>, (char, String)> {
        match self.missing {
            Some(m) => Err(m),
            None => Ok(self.ops),
        }
    }
}

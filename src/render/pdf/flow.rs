//! Flowing text for the prose pages: headings, wrapped paragraphs with hanging
//! bullets, and label–value lists, placed top to bottom with new pages as needed.

use crate::render::layout::{Align, MM_PER_PT};

use super::canvas::{Canvas, Face, Rgb, TextRun};
use super::{Ctx, Frame};

/// Flowing text placed top to bottom, starting new pages as needed.
pub(super) struct Flow<'c, 'a> {
    pub(super) ctx: &'c Frame<'a>,
    pages: Vec<Canvas<'a>>,
    /// Where the next line goes, mm from the top.
    pub(super) y: f64,
    /// Printed at the top of a page the flow starts inside an entry ("Row 5 …
    /// (continued)"), with its size; `None` between entries.
    continued: Option<(String, f64)>,
}

impl<'c, 'a> Flow<'c, 'a> {
    pub(super) fn new(ctx: &'c Ctx<'a>) -> Self {
        Self::on(&ctx.frame)
    }

    /// Flowing text on `frame`'s pages.
    pub(super) fn on(frame: &'c Frame<'a>) -> Self {
        let ctx = frame;
        Self {
            ctx,
            pages: vec![ctx.canvas()],
            y: ctx.top,
            continued: None,
        }
    }

    /// The current page, after starting a new one if `h` mm do not fit (with the
    /// continuation label, inside an entry).
    pub(super) fn room(&mut self, h: f64) -> &mut Canvas<'a> {
        if self.y + h > self.ctx.bottom && self.y > self.ctx.top {
            self.pages.push(self.ctx.canvas());
            self.y = self.ctx.top;
            if let Some((label, size)) = self.continued.clone() {
                let x = self.ctx.left();
                let baseline = self.y + size * MM_PER_PT * 0.95;
                self.pages_last().text(
                    x,
                    baseline,
                    Align::Left,
                    &TextRun::new(&label, Face::Bold, size).colored(Rgb::GREY),
                );
                self.y += size * MM_PER_PT * 1.3;
            }
        }
        self.pages_last()
    }

    /// Height of a page's content area, mm.
    pub(super) fn page_height(&self) -> f64 {
        self.ctx.bottom - self.ctx.top
    }

    /// Starts an entry `h` mm tall, labelled `label` where it runs onto another page:
    /// on a new page when it does not fit on this one but fits on a page of its own.
    pub(super) fn entry(&mut self, h: f64, label: String, size: f64) {
        self.room(h.min(self.page_height()));
        self.continued = Some((label, size));
    }

    /// Ends the entry begun with [`Flow::entry`].
    pub(super) fn end_entry(&mut self) {
        self.continued = None;
    }

    /// The height of a paragraph of `text` in `face` at `size`, `indent` mm in, mm.
    pub(super) fn paragraph_height(&self, text: &str, face: Face, size: f64, indent: f64) -> f64 {
        let lines = self
            .ctx
            .metrics
            .wrap(text, face, size, self.ctx.width() - indent)
            .len();
        lines as f64 * size * MM_PER_PT * 1.3
    }

    pub(super) fn gap(&mut self, mm: f64) {
        self.y += mm;
    }

    /// A bold heading, kept on the same page as the next lines.
    pub(super) fn heading(&mut self, text: &str, size: f64) {
        let lh = size * MM_PER_PT * 1.25;
        let x = self.ctx.left();
        self.room(lh + 14.0);
        let baseline = self.y + size * MM_PER_PT * 0.95;
        self.pages_last().text(
            x,
            baseline,
            Align::Left,
            &TextRun::new(text, Face::Bold, size),
        );
        self.y += lh + 0.8;
    }

    /// The page being filled.
    pub(super) fn pages_last(&mut self) -> &mut Canvas<'a> {
        if self.pages.is_empty() {
            self.pages.push(self.ctx.canvas());
        }
        let last = self.pages.len() - 1;
        &mut self.pages[last]
    }

    /// A wrapped paragraph; `bullet` hangs in the left indent.
    pub(super) fn paragraph(
        &mut self,
        text: &str,
        face: Face,
        size: f64,
        indent: f64,
        bullet: Option<&str>,
    ) {
        let lh = size * MM_PER_PT * 1.3;
        let x = self.ctx.left() + indent;
        let lines = self
            .ctx
            .metrics
            .wrap(text, face, size, self.ctx.width() - indent);
        for (i, line) in lines.iter().enumerate() {
            self.room(lh);
            let baseline = self.y + size * MM_PER_PT * 0.95;
            let c = self.pages_last();
            if i == 0 {
                if let Some(b) = bullet {
                    c.text(x - 3.5, baseline, Align::Left, &TextRun::new(b, face, size));
                }
            }
            c.text(x, baseline, Align::Left, &TextRun::new(line, face, size));
            self.y += lh;
        }
    }

    /// Label–value lines: label bold in a column `label_w` wide, value wrapped beside it.
    pub(super) fn key_values(&mut self, pairs: &[(String, String)], size: f64, label_w: f64) {
        let lh = size * MM_PER_PT * 1.3;
        let x = self.ctx.left();
        for (label, value) in pairs {
            let lines =
                self.ctx
                    .metrics
                    .wrap(value, Face::Regular, size, self.ctx.width() - label_w);
            let label_lines = self
                .ctx
                .metrics
                .wrap(label, Face::Bold, size, label_w - 2.0);
            let n = lines.len().max(label_lines.len()).max(1);
            self.room(lh * n as f64);
            let top = self.y;
            let c = self.pages_last();
            for (i, l) in label_lines.iter().enumerate() {
                let baseline = top + size * MM_PER_PT * 0.95 + i as f64 * lh;
                c.text(x, baseline, Align::Left, &TextRun::new(l, Face::Bold, size));
            }
            for (i, l) in lines.iter().enumerate() {
                let baseline = top + size * MM_PER_PT * 0.95 + i as f64 * lh;
                c.text(
                    x + label_w,
                    baseline,
                    Align::Left,
                    &TextRun::new(l, Face::Regular, size),
                );
            }
            self.y = top + lh * n as f64;
        }
    }

    pub(super) fn finish(self) -> Vec<Canvas<'a>> {
        self.pages
    }
}

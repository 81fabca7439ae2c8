//! Flowing text for the prose pages: headings, wrapped paragraphs with hanging
//! bullets, and label–value lists, placed top to bottom with new pages as needed.

use crate::chart::layout::{Align, MM_PER_PT};

use super::canvas::{Canvas, Face, TextRun};
use super::Ctx;

/// Flowing text placed top to bottom, starting new pages as needed.
pub(super) struct Flow<'c, 'a> {
    pub(super) ctx: &'c Ctx<'a>,
    pages: Vec<Canvas<'a>>,
    /// Where the next line goes, mm from the top.
    pub(super) y: f64,
}

impl<'c, 'a> Flow<'c, 'a> {
    pub(super) fn new(ctx: &'c Ctx<'a>) -> Self {
        Self {
            ctx,
            pages: vec![ctx.canvas()],
            y: ctx.top,
        }
    }

    /// The current page, after starting a new one if `h` mm do not fit.
    pub(super) fn room(&mut self, h: f64) -> &mut Canvas<'a> {
        if self.y + h > self.ctx.bottom && self.y > self.ctx.top {
            self.pages.push(self.ctx.canvas());
            self.y = self.ctx.top;
        }
        self.pages_last()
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

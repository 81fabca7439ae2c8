//! Settings gathered: rows moved onto the probe lengths and delays most rows use, where
//! the rig still passes the search's test and its confirmation.

use rayon::prelude::*;

use super::{Designer, Row};
use crate::data::design_space::Objective;
use crate::design::options::Choice;
use crate::design::result::{DesignedRow, SearchFigures, Spending};
use crate::design::search::RowSearch;
use crate::verdict::validate::Verdict;

impl Designer<'_> {
    /// Move rows onto the probe lengths and delays most rows use, where the rig still
    /// passes the search's test and then its confirmation; the objectives ranked before
    /// `settings` are never worsened (only the settings change, so motors stay; when
    /// `exceedance` ranks first, settings are left alone).
    pub(super) fn gather_settings(&self, rows: Vec<Vec<Row>>) -> Vec<Vec<Row>> {
        let objective = &self.space.objective;
        let settings_at = objective.iter().position(|o| *o == Objective::Settings);
        let exceedance_at = objective.iter().position(|o| *o == Objective::Exceedance);
        if exceedance_at < settings_at {
            return rows;
        }
        let probes: Vec<f64> = rows
            .iter()
            .flatten()
            .map(|r| r.result.row.probe_length_m)
            .collect();
        let delays: Vec<f64> = rows
            .iter()
            .flatten()
            .map(|r| r.result.row.delay_s)
            .collect();
        let count = |values: &[f64], v: f64| values.iter().filter(|&&x| x == v).count();
        // Values by how many rows use them, most first (ties: the smaller value).
        let ranked = |values: &[f64]| {
            let mut distinct: Vec<f64> = values.to_vec();
            distinct.sort_by(f64::total_cmp);
            distinct.dedup();
            distinct.sort_by(|&a, &b| {
                count(values, b)
                    .cmp(&count(values, a))
                    .then(a.total_cmp(&b))
            });
            distinct
        };
        let (top_p, top_d) = (ranked(&probes), ranked(&delays));
        let gather = |row: Row| {
            if row.result.verdict != Verdict::Pass {
                return row;
            }
            let (p, d) = (row.result.row.probe_length_m, row.result.row.delay_s);
            let better_p: Vec<f64> = top_p
                .iter()
                .copied()
                .filter(|&v| count(&probes, v) > count(&probes, p))
                .take(2)
                .collect();
            let better_d: Vec<f64> = top_d
                .iter()
                .copied()
                .filter(|&v| count(&delays, v) > count(&delays, d))
                .take(2)
                .collect();
            let mut pairs: Vec<(f64, f64)> = Vec::new();
            for &bp in &better_p {
                for &bd in &better_d {
                    pairs.push((bp, bd));
                }
            }
            pairs.extend(better_p.iter().map(|&bp| (bp, d)));
            pairs.extend(better_d.iter().map(|&bd| (p, bd)));
            pairs.truncate(3);
            self.regather(row, &pairs)
        };
        rows.into_par_iter()
            .map(|group| group.into_iter().map(gather).collect())
            .collect()
    }

    /// `row` with the first of `pairs` (probe, delay) that passes the search's test and
    /// its confirmation, or `row` as it was.
    fn regather(&self, mut row: Row, pairs: &[(f64, f64)]) -> Row {
        if pairs.is_empty() {
            return row;
        }
        let r = &row.result.row;
        let solver = &row.design.solver_rig;
        let options = self.chart_options.options(r.from_kg, r.to_kg, solver);
        let index = |values: &[f64], v: f64| values.iter().position(|&x| x == v);
        let Some(base) = (|| {
            Some(Choice {
                parachutes: options.parachutes.iter().position(|c| *c == r.parachutes)?,
                primary: options.primary.iter().position(|p| *p == r.primary)?,
                sustainer: options.sustainer.iter().position(|p| *p == r.sustainer)?,
                probe: index(&options.probes_m, r.probe_length_m)?,
                delay: index(&options.delays_s, r.delay_s)?,
            })
        })() else {
            return row;
        };
        let mut search = RowSearch::new(
            &self.judge,
            &options,
            self.budget.search,
            &self.space.objective,
        )
        .with_cache(self.cache);
        for &(p, d) in pairs {
            let (Some(probe), Some(delay)) =
                (index(&options.probes_m, p), index(&options.delays_s, d))
            else {
                continue;
            };
            let c = Choice {
                probe,
                delay,
                ..base
            };
            let found = search.test(c);
            if found.verdict != Verdict::Pass {
                continue;
            }
            let result = self.confirm(&options.row(c));
            let cases: u64 = result.temperatures.iter().map(|t| t.cases_run()).sum();
            row.design.confirmation_cases += cases;
            row.design.confirmations += 1;
            if result.verdict == Verdict::Pass {
                let mut design = DesignedRow::new(
                    solver,
                    &result,
                    &self.judge.acceptance.criteria,
                    SearchFigures::of(&found),
                    Spending {
                        candidates_tried: row.design.candidates_tried,
                        search_cases: row.design.search_cases,
                        confirmation_cases: row.design.confirmation_cases,
                        confirmations: row.design.confirmations,
                    },
                );
                design.split_tried = row.design.split_tried;
                design.gathered = true;
                row = Row { design, result };
                break;
            }
        }
        row.design.search_cases += search.spent();
        row.design.candidates_tried += search.candidates();
        row
    }
}

//! What the design may choose for one row: the clusters in the descent-velocity band,
//! the realisable pack levels near the target ratio, the probe lengths and the delays —
//! each list holding the solver's own choice, so that the solver's rig is always a
//! candidate.
//!
//! Levels come from [`Pack::level_options`] and packs from [`pack_rig`], so every
//! pack the design names is a motor combination the pack rules allow.

use serde::Serialize;

use crate::data::design_space::{DesignSpace, LevelSpace};
use crate::data::{Catalogue, Pack};
use crate::model::units::G;
use crate::solver::{
    pack_rig, parachute_clusters, standard_v0, v0_in_band, PackRig, ParachuteRig, RiggingRow,
};

/// Every realisable level of one pack, ascending, with its pack.
#[derive(Debug, Clone)]
pub struct PackLevels {
    target_ratio_g: f64,
    window_g: f64,
    packs: Vec<PackRig>,
    /// Every pack the motors make (when the space allows it), the table's levels
    /// among them.
    every: Vec<PackRig>,
}

impl PackLevels {
    /// The realisable levels of `pack` up to what a chart to `max_mass_kg` can use.
    pub fn new(pack: &Pack, space: LevelSpace, max_mass_kg: f64) -> PackLevels {
        let packs = pack
            .level_options(max_mass_kg)
            .iter()
            .filter_map(|o| o.combination.as_ref().map(|c| pack_rig(pack, c)))
            .collect();
        let every = if space.any_pack {
            // No pack above the window's top at the heaviest load is ever allowed.
            let top = (pack.target_ratio_g + space.ratio_within_g) * G * max_mass_kg;
            pack.every_pack(top.ceil() as i64)
                .iter()
                .filter_map(|o| o.combination.as_ref().map(|c| pack_rig(pack, c)))
                .collect()
        } else {
            Vec::new()
        };
        PackLevels {
            target_ratio_g: pack.target_ratio_g,
            window_g: space.ratio_within_g,
            packs,
            every,
        }
    }

    /// The levels allowed for loads `from_kg`–`to_kg`: thrust/mass within the window at
    /// both ends, plus `solver` (the solver's pack for the row). Ascending by thrust.
    /// `every`: from every pack the motors make, not only the table's levels.
    fn allowed(&self, from_kg: f64, to_kg: f64, solver: &PackRig, every: bool) -> Vec<PackRig> {
        let (lo, hi) = (
            self.target_ratio_g - self.window_g,
            self.target_ratio_g + self.window_g,
        );
        let list = if every && !self.every.is_empty() {
            &self.every
        } else {
            &self.packs
        };
        let mut out: Vec<PackRig> = list
            .iter()
            .filter(|p| {
                let n = p.thrust_kn * 1e3;
                n / (to_kg * G) >= lo - 1e-12 && n / (from_kg * G) <= hi + 1e-12
            })
            .cloned()
            .collect();
        if !out.iter().any(|p| p.thrust_kn == solver.thrust_kn) {
            out.push(solver.clone());
            out.sort_by(|a, b| a.thrust_kn.total_cmp(&b.thrust_kn));
        }
        out
    }
}

/// Where a pack sits in a row's window ([`ChartOptions::primary_edge`]): the window in G
/// around the target, and the nearest pack of the motors the window leaves out above
/// and below the pack, where the pack is the highest (lowest) the window allows.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowEdge {
    /// The window's bottom and top, thrust/mass in G.
    pub window_g: [f64; 2],
    /// The nearest weaker pack the window leaves out, when the pack is the weakest
    /// the window allows for the row.
    pub below: Option<PackRig>,
    /// The nearest stronger pack the window leaves out, when the pack is the
    /// strongest the window allows for the row.
    pub above: Option<PackRig>,
}

impl PackLevels {
    /// Where `rig` sits in the window of loads `from_kg`–`to_kg` (see [`WindowEdge`]).
    fn edge(&self, from_kg: f64, to_kg: f64, solver: &PackRig, rig: &PackRig) -> WindowEdge {
        let every = !self.every.is_empty();
        let allowed = self.allowed(from_kg, to_kg, solver, every);
        let list = if every { &self.every } else { &self.packs };
        let (lo, hi) = (
            allowed.first().map_or(f64::NEG_INFINITY, |p| p.thrust_kn),
            allowed.last().map_or(f64::INFINITY, |p| p.thrust_kn),
        );
        let below = (rig.thrust_kn <= lo)
            .then(|| {
                list.iter()
                    .filter(|p| p.thrust_kn < rig.thrust_kn)
                    .max_by(|a, b| a.thrust_kn.total_cmp(&b.thrust_kn))
                    .cloned()
            })
            .flatten();
        let above = (rig.thrust_kn >= hi)
            .then(|| {
                list.iter()
                    .filter(|p| p.thrust_kn > rig.thrust_kn)
                    .min_by(|a, b| a.thrust_kn.total_cmp(&b.thrust_kn))
                    .cloned()
            })
            .flatten();
        WindowEdge {
            window_g: [
                self.target_ratio_g - self.window_g,
                self.target_ratio_g + self.window_g,
            ],
            below,
            above,
        }
    }
}

/// Where a cluster sits among those the descent-velocity band allows a row
/// ([`ChartOptions::cluster_edge`]): the nearest clusters the band leaves out, smaller and
/// larger, where the row's cluster is the smallest (largest) allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct ClusterEdge {
    /// The nearest smaller cluster left out (it descends too fast).
    pub smaller: Option<ParachuteRig>,
    /// The nearest larger cluster left out (it descends too slowly).
    pub larger: Option<ParachuteRig>,
}

/// The choice lists shared by every row of a chart, from which
/// [`ChartOptions::options`] takes one row's [`Options`].
#[derive(Debug, Clone)]
pub struct ChartOptions {
    clusters: Vec<ParachuteRig>,
    any_cluster_in_band: bool,
    band: crate::data::DescentVelocity,
    primary: PackLevels,
    sustainer: PackLevels,
    /// Probe lengths allowed, m, ascending.
    pub probes_m: Vec<f64>,
    /// Delays allowed, s, ascending.
    pub delays_s: Vec<f64>,
}

impl ChartOptions {
    /// The lists of `cat` under `space`, with the probe lengths and delays given (the
    /// field sets with the system's values, or the sets of a budget of them).
    pub fn new(
        cat: &Catalogue,
        space: &DesignSpace,
        probes_m: Vec<f64>,
        delays_s: Vec<f64>,
    ) -> ChartOptions {
        let sys = cat.system();
        ChartOptions {
            clusters: parachute_clusters(cat),
            any_cluster_in_band: space.any_cluster_in_band,
            band: sys.descent_velocity.clone(),
            primary: PackLevels::new(cat.primary(), space.primary, sys.max_mass_kg),
            sustainer: PackLevels::new(cat.sustainer(), space.sustainer, sys.max_mass_kg),
            probes_m,
            delays_s,
        }
    }

    /// Whether the space allows packs between the table's levels
    /// ([`ChartOptions::options_every_pack`] differs from [`ChartOptions::options`]).
    pub fn has_every_pack(&self) -> bool {
        !self.primary.every.is_empty() || !self.sustainer.every.is_empty()
    }

    /// Where `rig`'s primary pack sits in the window of its row (`solver`: the
    /// solver's rig of the row it was cut from).
    pub fn primary_edge(&self, rig: &RiggingRow, solver: &RiggingRow) -> WindowEdge {
        self.primary
            .edge(rig.from_kg, rig.to_kg, &solver.primary, &rig.primary)
    }

    /// Where `rig`'s sustainer pack sits in the window of its row.
    pub fn sustainer_edge(&self, rig: &RiggingRow, solver: &RiggingRow) -> WindowEdge {
        self.sustainer
            .edge(rig.from_kg, rig.to_kg, &solver.sustainer, &rig.sustainer)
    }

    /// Where `rig`'s cluster sits among those the band allows its row (none left out
    /// where the space holds the solver's cluster only: the band is then no bound).
    pub fn cluster_edge(&self, rig: &RiggingRow, solver: &RiggingRow) -> ClusterEdge {
        if !self.any_cluster_in_band {
            return ClusterEdge {
                smaller: None,
                larger: None,
            };
        }
        let o = self.options_of(rig.from_kg, rig.to_kg, solver, false);
        let area = rig.parachutes.drag_area_m2;
        let (lo, hi) = (
            o.parachutes.first().map_or(area, |c| c.drag_area_m2),
            o.parachutes.last().map_or(area, |c| c.drag_area_m2),
        );
        let smaller = (area <= lo)
            .then(|| {
                self.clusters
                    .iter()
                    .filter(|c| c.drag_area_m2 < area)
                    .max_by(|a, b| a.drag_area_m2.total_cmp(&b.drag_area_m2))
                    .cloned()
            })
            .flatten();
        let larger = (area >= hi)
            .then(|| {
                self.clusters
                    .iter()
                    .filter(|c| c.drag_area_m2 > area)
                    .min_by(|a, b| a.drag_area_m2.total_cmp(&b.drag_area_m2))
                    .cloned()
            })
            .flatten();
        ClusterEdge { smaller, larger }
    }

    /// The options of a row `from_kg`–`to_kg` whose solver rig is `solver`.
    pub fn options(&self, from_kg: f64, to_kg: f64, solver: &RiggingRow) -> Options {
        self.options_of(from_kg, to_kg, solver, false)
    }

    /// As [`ChartOptions::options`], with every pack the motors make within the window
    /// (for a pack whose space has `any_pack`).
    pub fn options_every_pack(&self, from_kg: f64, to_kg: f64, solver: &RiggingRow) -> Options {
        self.options_of(from_kg, to_kg, solver, true)
    }

    fn options_of(&self, from_kg: f64, to_kg: f64, solver: &RiggingRow, every: bool) -> Options {
        let mut parachutes: Vec<ParachuteRig> = if self.any_cluster_in_band {
            self.clusters
                .iter()
                .filter(|c| {
                    v0_in_band(&self.band, standard_v0(from_kg, c.drag_area_m2))
                        && v0_in_band(&self.band, standard_v0(to_kg, c.drag_area_m2))
                })
                .cloned()
                .collect()
        } else {
            Vec::new()
        };
        if !parachutes.contains(&solver.parachutes) {
            parachutes.push(solver.parachutes.clone());
            parachutes.sort_by(|a, b| a.drag_area_m2.total_cmp(&b.drag_area_m2));
        }
        let near = |values: &[f64], x: f64| values.iter().position(|&v| (v - x).abs() <= 1e-9);
        Options {
            from_kg,
            to_kg,
            primary: self.primary.allowed(from_kg, to_kg, &solver.primary, every),
            sustainer: self
                .sustainer
                .allowed(from_kg, to_kg, &solver.sustainer, every),
            parachutes,
            probes_m: self.probes_m.clone(),
            delays_s: self.delays_s.clone(),
            solver_probe: near(&self.probes_m, solver.probe_length_m),
            solver_delay: near(&self.delays_s, solver.delay_s),
            solver: solver.clone(),
        }
    }
}

/// One rig of a row's options, as indices into its lists.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub struct Choice {
    /// Index into [`Options::parachutes`].
    pub parachutes: usize,
    /// Index into [`Options::primary`].
    pub primary: usize,
    /// Index into [`Options::sustainer`].
    pub sustainer: usize,
    /// Index into [`Options::probes_m`].
    pub probe: usize,
    /// Index into [`Options::delays_s`].
    pub delay: usize,
}

/// What the design may choose for one row.
#[derive(Debug, Clone)]
pub struct Options {
    /// Lightest load, kg.
    pub from_kg: f64,
    /// Heaviest load, kg.
    pub to_kg: f64,
    /// Clusters, ascending by drag area.
    pub parachutes: Vec<ParachuteRig>,
    /// Primary packs, ascending by thrust.
    pub primary: Vec<PackRig>,
    /// Sustainer packs, ascending by thrust.
    pub sustainer: Vec<PackRig>,
    /// Probe lengths, m, ascending.
    pub probes_m: Vec<f64>,
    /// Delays, s, ascending.
    pub delays_s: Vec<f64>,
    solver_probe: Option<usize>,
    solver_delay: Option<usize>,
    solver: RiggingRow,
}

impl Options {
    /// The solver's rig as a choice, when every setting of it is allowed (a probe
    /// length or delay held at another value for the whole chart excludes it).
    pub fn solver_choice(&self) -> Option<Choice> {
        let s = &self.solver;
        Some(Choice {
            parachutes: self.parachutes.iter().position(|c| *c == s.parachutes)?,
            primary: self.primary.iter().position(|p| *p == s.primary)?,
            sustainer: self.sustainer.iter().position(|p| *p == s.sustainer)?,
            probe: self.solver_probe?,
            delay: self.solver_delay?,
        })
    }

    /// The solver's rig of the row this one was cut from.
    pub fn solver_rig(&self) -> &RiggingRow {
        &self.solver
    }

    /// The rigging row of `c`.
    pub fn row(&self, c: Choice) -> RiggingRow {
        RiggingRow {
            from_kg: self.from_kg,
            to_kg: self.to_kg,
            parachutes: self.parachutes[c.parachutes].clone(),
            primary: self.primary[c.primary].clone(),
            sustainer: self.sustainer[c.sustainer].clone(),
            probe_length_m: self.probes_m[c.probe],
            delay_s: self.delays_s[c.delay],
        }
    }

    /// Motors in both packs of `c`.
    pub fn motors(&self, c: Choice) -> u32 {
        self.primary[c.primary].motor_count + self.sustainer[c.sustainer].motor_count
    }

    /// Number of choices in the lists (the size of the row's design space).
    pub fn size(&self) -> usize {
        self.parachutes.len()
            * self.primary.len()
            * self.sustainer.len()
            * self.probes_m.len()
            * self.delays_s.len()
    }
}

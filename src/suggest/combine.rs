//! Changes made together, where no single change certifies the failing rows: a chain
//! from one single change, each step extended by the closest change of each kind not
//! in it ([`extended`]), the nearest of those extended again, up to [`MAX_CHANGES`].

use super::change::Change;
use super::trial::Trial;

/// The most changes made together in one trial.
pub const MAX_CHANGES: usize = 4;

/// `start` with the closest change of each kind not in it ([`closest_of_each_kind`]),
/// closest first: the combinations one step of a chain tries. A kind that freed
/// nothing alone is not added: on the embedded data every such pair left what its
/// other change left. Equal kg keep the order the kinds were tried in (their rank,
/// hardware first, then the data's order).
pub(super) fn extended(start: &[Change], trials: &[Trial], base_kg: f64) -> Vec<Vec<Change>> {
    let mut more = closest_of_each_kind(trials, base_kg);
    more.retain(|t| start.iter().all(|c| c.kind != t.changes[0].kind));
    // Stable: equal kg keep the order tried.
    more.sort_by(|a, b| a.kg_not_passing.total_cmp(&b.kg_not_passing));
    more.into_iter()
        .map(|t| {
            let mut v = start.to_vec();
            v.push(t.changes[0]);
            v
        })
        .collect()
}

/// The same changes, whatever their order.
pub(super) fn same_changes(a: &[Change], b: &[Change]) -> bool {
    a.len() == b.len() && a.iter().all(|c| b.contains(c))
}

/// For the trials of single changes: the closest trial of each kind (fewest kg left
/// not passing; the earlier tried on a tie) among the kinds that freed some load alone
/// (`base_kg` is what the data as they are leave), in the data's order.
pub(super) fn closest_of_each_kind(trials: &[Trial], base_kg: f64) -> Vec<&Trial> {
    let mut best: Vec<&Trial> = Vec::new();
    for (t, kind) in trials
        .iter()
        .filter(|t| t.refused.is_none())
        .filter_map(|t| Some((t, t.single()?.kind)))
    {
        match best.iter_mut().find(|b| b.alone_of(kind)) {
            Some(b) if t.kg_not_passing < b.kg_not_passing => *b = t,
            Some(_) => {}
            None => best.push(t),
        }
    }
    best.retain(|t| t.frees_some(base_kg));
    best
}

#[cfg(test)]
mod tests {
    use super::super::tests::trial;
    use super::*;
    use crate::data::design_space::ChangeKind;
    use crate::suggest::change::words;

    #[test]
    fn pairs_and_triples_extend_the_nearest_by_the_closest_change_of_each_other_kind() {
        use ChangeKind::*;
        let trials = [
            trial(AddPrimaryMotor, 5.0, 40.0, false),
            trial(AddPrimaryMotor, 10.0, 0.0, true),
            trial(AddPrimaryMotor, 15.0, 30.0, false),
            trial(PrimaryBurnTime, 0.95, 50.0, false),
            trial(PrimaryBurnTime, 1.05, 50.0, false),
            trial(SustainerBurnTime, 1.1, 10.0, false),
            // Frees nothing alone (60 kg not passing as the data are): never added.
            trial(ThrustTolerance, 0.5, 60.0, false),
        ];
        let c = |kind, value| Change { kind, value };
        let values = |v: &[Vec<Change>]| -> Vec<Vec<f64>> {
            v.iter()
                .map(|p| p.iter().map(|c| c.value).collect())
                .collect()
        };
        // From the nearest single change, 1.1 (10 kg): the closest of each other kind,
        // closest first: 15 kN (30 kg; the refused 10 kN never), then 0.95 (the
        // earlier of two at 50 kg). One pair per other kind, not every pair of kinds.
        let pairs = extended(&[c(SustainerBurnTime, 1.1)], &trials, 60.0);
        assert_eq!(values(&pairs), [vec![1.1, 15.0], vec![1.1, 0.95]]);
        assert_eq!(
            words(&pairs[0]),
            "sustainer burn time × 1.1 and add a 15 kN primary motor"
        );
        // From a hardware change (15 kN) the chain takes the others' closest.
        let from_motor = extended(&[c(AddPrimaryMotor, 15.0)], &trials, 60.0);
        assert_eq!(values(&from_motor), [vec![15.0, 1.1], vec![15.0, 0.95]]);
        // A pair takes the closest of each kind it lacks.
        let triples = extended(&pairs[1], &trials, 60.0);
        assert_eq!(values(&triples), [vec![1.1, 0.95, 15.0]]);
        assert_eq!(
            words(&triples[0]),
            "sustainer burn time × 1.1, primary burn time × 0.95 and add a 15 kN primary motor"
        );
        assert!(same_changes(
            &triples[0],
            &[
                c(AddPrimaryMotor, 15.0),
                c(PrimaryBurnTime, 0.95),
                c(SustainerBurnTime, 1.1)
            ]
        ));
        assert!(!same_changes(&pairs[0], &pairs[1]));
    }
}
